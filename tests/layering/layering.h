#pragma once
// The layering check (docs/architecture.md): every `#include "..."` of a project file against the
// layer order of cmake/layers.txt. A file's module is `clearance/<m>/...` -> <m>, else its first
// directory (db/, web/, rig/, idl_gen/). A module may include its own headers and those of
// modules in lower layers only; every module the tree holds must be declared.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace clearrig::layering {

/// Module name -> layer index (0 = bottom), as declared.
struct Layers {
  std::map<std::string, int> layer_of;
  std::vector<std::vector<std::string>> layers;  ///< bottom first
};

/// One include against the declared order (or a file in an undeclared module).
struct Violation {
  std::string file;     ///< path relative to the root
  int line = 0;         ///< 1-based line of the include (0: the module itself is undeclared)
  std::string from;     ///< module of the file
  std::string to;       ///< module included ("" for an undeclared module)
  std::string include;  ///< the included path as written
  std::string Text() const;
};

/// Parses a layers file: one layer per line, bottom first, module names separated by blanks,
/// `#` starts a comment. Throws std::runtime_error naming the file and line for a module
/// declared twice or a malformed name.
Layers ParseLayers(const std::filesystem::path& file);

/// The module of a path relative to the root ("clearance/poly/x.h" -> "poly", "db/x.h" -> "db"),
/// or "" for a path outside the checked trees.
std::string ModuleOf(const std::string& relative_path);

/// Checks every .h/.cc/.cpp file under root/<dir> for each of `dirs` (e.g. "clearance", "db").
std::vector<Violation> Check(const std::filesystem::path& root, const std::vector<std::string>& dirs, const Layers& layers);

}  // namespace clearrig::layering
