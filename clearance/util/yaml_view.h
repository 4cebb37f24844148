#pragma once
// A checked, location-aware view of a YAML node for parsing user input (campaign files).
// Every error is a clearance::InputError naming file:line:column, the dotted field path and
// what was expected. A map view records the keys it was asked for; Finish() rejects the rest
// with a "did you mean" suggestion.

#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "clearance/util/error.h"

namespace clearance {

/// Read-only view of one YAML node with its source file and field path. Cheap to copy (shares the
/// record of used keys with its copies).
class YamlView {
 public:
  /// Wraps `node` read from `file`; `path` is the dotted field path ("" for the document root).
  YamlView(YAML::Node node, std::string file, std::string path = "");

  /// Parses YAML text; throws InputError with the parser's line/column on a syntax error.
  static YamlView Parse(const std::string& text, const std::string& file);
  /// Reads and parses a file; throws InputError when it cannot be read.
  static YamlView Load(const std::string& file);

  bool IsMap() const { return node_.IsMap(); }
  bool IsSequence() const { return node_.IsSequence(); }
  bool IsScalar() const { return node_.IsScalar(); }
  /// True when this map has `key` (marks it as used).
  bool Has(const std::string& key) const;
  /// The child at `key`; throws InputError "missing required key" when absent. Requires a map.
  YamlView Get(const std::string& key) const;
  /// The child at `key`, or nullopt when absent.
  std::optional<YamlView> Find(const std::string& key) const;
  /// Number of elements of a sequence (throws when not a sequence).
  std::size_t Size() const;
  /// The i-th element of a sequence.
  YamlView At(std::size_t i) const;
  /// Keys of a map in file order (all marked used).
  std::vector<std::string> Keys() const;

  /// This scalar as a finite double; throws when not a number.
  double AsDouble() const;
  /// This scalar as an integer in [lo, hi]; throws otherwise.
  long long AsInt(long long lo, long long hi) const;
  /// This scalar as a string.
  std::string AsString() const;
  /// This scalar as a bool (true/false/yes/no).
  bool AsBool() const;
  /// This sequence of numbers.
  std::vector<double> AsDoubles() const;
  /// This sequence of strings.
  std::vector<std::string> AsStrings() const;
  /// One of `allowed` (error lists them and suggests the closest).
  std::string AsEnum(const std::vector<std::string>& allowed) const;

  /// Convenience: child number with default when absent.
  double Double(const std::string& key, double fallback) const;
  /// Convenience: required child number.
  double Double(const std::string& key) const;
  /// Convenience: child integer with default, checked against [lo, hi].
  long long Int(const std::string& key, long long fallback, long long lo, long long hi) const;
  /// Convenience: child string with default.
  std::string String(const std::string& key, const std::string& fallback) const;
  /// Convenience: required child string.
  std::string String(const std::string& key) const;
  /// Convenience: child bool with default.
  bool Bool(const std::string& key, bool fallback) const;
  /// A two-element [lo, hi] sequence with lo < hi (lo <= hi when allow_equal).
  std::pair<double, double> Range(const std::string& key, bool allow_equal = false) const;

  /// Throws InputError for the first key of this map that nobody asked for, with a suggestion.
  void Finish() const;
  /// An InputError at this node's location.
  InputError Error(const std::string& message) const;

  /// Dotted field path of this node.
  const std::string& path() const { return path_; }
  /// Source file name.
  const std::string& file() const { return file_; }
  /// 1-based line of this node (0 when unknown).
  int line() const;
  /// The underlying node (for code that needs to re-emit it).
  const YAML::Node& node() const { return node_; }

 private:
  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::shared_ptr<std::set<std::string>> used_;
};

/// Levenshtein edit distance (for "did you mean").
std::size_t EditDistance(const std::string& a, const std::string& b);
/// The candidate closest to `word` when within a small edit distance, else "".
std::string ClosestMatch(const std::string& word, const std::vector<std::string>& candidates);

/// Runs f() and rethrows a core std::invalid_argument (not already an InputError) at `node`'s
/// file:line:column, so errors from model/law validation name the campaign entry they came from.
template <typename F>
auto RethrowAt(const YamlView& node, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw node.Error(e.what());
  }
}

}  // namespace clearance
