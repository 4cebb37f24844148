#include "tests/layering/layering.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace clearrig::layering {
namespace fs = std::filesystem;

std::string Violation::Text() const {
  if (line == 0) return file + ": module '" + from + "' is not declared in the layers file";
  return file + ":" + std::to_string(line) + ": " + from + " -> " + to + " (#include \"" + include +
         "\"): '" + to + "' is not below '" + from + "' in the layers file";
}

Layers ParseLayers(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot read the layers file");
  Layers out;
  std::string text;
  int line_no = 0;
  while (std::getline(in, text)) {
    ++line_no;
    if (const auto hash = text.find('#'); hash != std::string::npos) text.erase(hash);
    std::istringstream words(text);
    std::vector<std::string> layer;
    for (std::string m; words >> m;) {
      const bool ok = std::all_of(m.begin(), m.end(), [](unsigned char c) { return std::islower(c) || std::isdigit(c) || c == '_'; });
      if (!ok) throw std::runtime_error(file.string() + ":" + std::to_string(line_no) + ": bad module name '" + m + "'");
      if (out.layer_of.count(m) != 0) {
        throw std::runtime_error(file.string() + ":" + std::to_string(line_no) + ": module '" + m + "' declared twice");
      }
      out.layer_of[m] = static_cast<int>(out.layers.size());
      layer.push_back(m);
    }
    if (!layer.empty()) out.layers.push_back(std::move(layer));
  }
  if (out.layers.empty()) throw std::runtime_error(file.string() + ": no layers declared");
  return out;
}

std::string ModuleOf(const std::string& p) {
  const auto slash = p.find('/');
  if (slash == std::string::npos) return "";
  const std::string top = p.substr(0, slash);
  if (top != "clearance") return top;
  const auto second = p.find('/', slash + 1);
  return second == std::string::npos ? "" : p.substr(slash + 1, second - slash - 1);
}

namespace {

// The quoted include of a line ("" when the line is not `#include "..."`).
std::string QuotedInclude(const std::string& line) {
  size_t i = line.find_first_not_of(" \t");
  if (i == std::string::npos || line[i] != '#') return "";
  i = line.find_first_not_of(" \t", i + 1);
  if (i == std::string::npos || line.compare(i, 7, "include") != 0) return "";
  i = line.find_first_not_of(" \t", i + 7);
  if (i == std::string::npos || line[i] != '"') return "";
  const size_t end = line.find('"', i + 1);
  return end == std::string::npos ? "" : line.substr(i + 1, end - i - 1);
}

}  // namespace

std::vector<Violation> Check(const fs::path& root, const std::vector<std::string>& dirs, const Layers& layers) {
  std::vector<Violation> out;
  std::vector<fs::path> files;
  for (const auto& d : dirs) {
    if (!fs::is_directory(root / d)) throw std::runtime_error((root / d).string() + ": no such directory");
    for (const auto& e : fs::recursive_directory_iterator(root / d)) {
      const auto ext = e.path().extension();
      if (e.is_regular_file() && (ext == ".h" || ext == ".cc" || ext == ".cpp")) files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    const std::string rel = fs::relative(f, root).generic_string();
    const std::string from = ModuleOf(rel);
    const auto from_layer = layers.layer_of.find(from);
    if (from_layer == layers.layer_of.end()) {
      out.push_back(Violation{rel, 0, from, "", ""});
      continue;
    }
    std::ifstream in(f);
    std::string line;
    int line_no = 0;
    while (std::getline(in, line)) {
      ++line_no;
      const std::string inc = QuotedInclude(line);
      if (inc.empty()) continue;
      const std::string to = ModuleOf(inc);
      if (to.empty() || to == from) continue;  // a header beside the file, or its own module
      const auto to_layer = layers.layer_of.find(to);
      if (to_layer == layers.layer_of.end() || to_layer->second >= from_layer->second) {
        out.push_back(Violation{rel, line_no, from, to, inc});
      }
    }
  }
  return out;
}

}  // namespace clearrig::layering
