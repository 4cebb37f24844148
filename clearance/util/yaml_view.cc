#include "clearance/util/yaml_view.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace clearance {

YamlView::YamlView(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)),
      used_(std::make_shared<std::set<std::string>>()) {}

YamlView YamlView::Parse(const std::string& text, const std::string& file) {
  try {
    return YamlView(YAML::Load(text), file);
  } catch (const YAML::Exception& e) {
    throw InputError(file, e.mark.line + 1, e.mark.column + 1, "", "YAML syntax error: " + e.msg);
  }
}

YamlView YamlView::Load(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file, 0, 0, "", "cannot read the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return Parse(ss.str(), file);
}

int YamlView::line() const {
  const YAML::Mark m = node_.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

InputError YamlView::Error(const std::string& message) const {
  const YAML::Mark m = node_.Mark();
  const int line = m.line >= 0 ? m.line + 1 : 0;
  const int col = m.column >= 0 ? m.column + 1 : 0;
  return InputError(file_, line, col, path_.empty() ? "(document)" : path_, message);
}

bool YamlView::Has(const std::string& key) const {
  if (!node_.IsMap()) return false;
  used_->insert(key);
  return static_cast<bool>(node_[key]);
}

YamlView YamlView::Get(const std::string& key) const {
  if (!node_.IsMap()) throw Error("expected a map with key '" + key + "'");
  used_->insert(key);
  YAML::Node child = node_[key];
  if (!child) throw Error("missing required key '" + key + "'");
  return YamlView(child, file_, path_.empty() ? key : path_ + "." + key);
}

std::optional<YamlView> YamlView::Find(const std::string& key) const {
  if (!node_.IsMap()) {
    if (node_.IsNull() || !node_.IsDefined()) return std::nullopt;
    throw Error("expected a map");
  }
  used_->insert(key);
  YAML::Node child = node_[key];
  if (!child || child.IsNull()) return std::nullopt;
  return YamlView(child, file_, path_.empty() ? key : path_ + "." + key);
}

std::size_t YamlView::Size() const {
  if (!node_.IsSequence()) throw Error("expected a list");
  return node_.size();
}

YamlView YamlView::At(std::size_t i) const {
  if (!node_.IsSequence()) throw Error("expected a list");
  return YamlView(node_[i], file_, path_ + "[" + std::to_string(i) + "]");
}

namespace {

// The text of map key `key`; throws InputError at it when it is a map or a list (a tag glued to
// a key, "{!sector: {...}}", or a complex key "? [a, b]": as<std::string>() would throw
// yaml-cpp's TypedBadConversion).
std::string KeyOf(const YAML::Node& key, const std::string& file, const std::string& path) {
  if (key.IsNull()) return "null";  // as yaml-cpp's as<std::string>() spells it
  if (!key.IsScalar()) throw YamlView(key, file, path).Error("a map key must be a plain scalar");
  return key.Scalar();
}

}  // namespace

std::vector<std::string> YamlView::Keys() const {
  if (!node_.IsMap()) throw Error("expected a map");
  std::vector<std::string> keys;
  for (const auto& kv : node_) {
    keys.push_back(KeyOf(kv.first, file_, path_));
    used_->insert(keys.back());
  }
  return keys;
}

double YamlView::AsDouble() const {
  if (!node_.IsScalar()) throw Error("expected a number");
  const std::string s = node_.Scalar();
  std::size_t pos = 0;
  double v = 0;
  try {
    v = std::stod(s, &pos);
  } catch (const std::exception&) {
    throw Error("expected a number, got '" + s + "'");
  }
  while (pos < s.size() && std::isspace(static_cast<unsigned char>(s[pos]))) ++pos;
  if (pos != s.size()) throw Error("expected a number, got '" + s + "'");
  if (!std::isfinite(v)) throw Error("expected a finite number, got '" + s + "'");
  return v;
}

long long YamlView::AsInt(long long lo, long long hi) const {
  const double v = AsDouble();
  if (v != std::floor(v)) throw Error("expected an integer, got " + node_.Scalar());
  if (v < static_cast<double>(lo) || v > static_cast<double>(hi))
    throw Error("expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                "], got " + node_.Scalar());
  return static_cast<long long>(v);
}

std::string YamlView::AsString() const {
  if (!node_.IsScalar()) throw Error("expected a string");
  return node_.Scalar();
}

bool YamlView::AsBool() const {
  if (!node_.IsScalar()) throw Error("expected true or false");
  const std::string s = node_.Scalar();
  if (s == "true" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "no" || s == "off") return false;
  throw Error("expected true or false, got '" + s + "'");
}

std::vector<double> YamlView::AsDoubles() const {
  if (node_.IsScalar()) return {AsDouble()};
  std::vector<double> out;
  for (std::size_t i = 0; i < Size(); ++i) out.push_back(At(i).AsDouble());
  return out;
}

std::vector<std::string> YamlView::AsStrings() const {
  if (node_.IsScalar()) return {AsString()};
  std::vector<std::string> out;
  for (std::size_t i = 0; i < Size(); ++i) out.push_back(At(i).AsString());
  return out;
}

std::string YamlView::AsEnum(const std::vector<std::string>& allowed) const {
  const std::string s = AsString();
  if (std::find(allowed.begin(), allowed.end(), s) != allowed.end()) return s;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  std::string msg = "unknown value '" + s + "'; expected one of: " + list;
  const std::string close = ClosestMatch(s, allowed);
  if (!close.empty()) msg += " (did you mean '" + close + "'?)";
  throw Error(msg);
}

double YamlView::Double(const std::string& key, double fallback) const {
  auto c = Find(key);
  return c ? c->AsDouble() : fallback;
}
double YamlView::Double(const std::string& key) const { return Get(key).AsDouble(); }
long long YamlView::Int(const std::string& key, long long fallback, long long lo, long long hi) const {
  auto c = Find(key);
  return c ? c->AsInt(lo, hi) : fallback;
}
std::string YamlView::String(const std::string& key, const std::string& fallback) const {
  auto c = Find(key);
  return c ? c->AsString() : fallback;
}
std::string YamlView::String(const std::string& key) const { return Get(key).AsString(); }
bool YamlView::Bool(const std::string& key, bool fallback) const {
  auto c = Find(key);
  return c ? c->AsBool() : fallback;
}

std::pair<double, double> YamlView::Range(const std::string& key, bool allow_equal) const {
  YamlView r = Get(key);
  if (!r.IsSequence() || r.Size() != 2) throw r.Error("expected [lo, hi]");
  const double lo = r.At(0).AsDouble();
  const double hi = r.At(1).AsDouble();
  if (allow_equal ? lo > hi : lo >= hi)
    throw r.Error("expected lo " + std::string(allow_equal ? "<=" : "<") + " hi");
  return {lo, hi};
}

void YamlView::Finish() const {
  if (!node_.IsMap()) return;
  std::vector<std::string> known(used_->begin(), used_->end());
  for (const auto& kv : node_) {
    const std::string key = KeyOf(kv.first, file_, path_);
    if (used_->count(key)) continue;
    std::string msg = "unknown key '" + key + "'";
    const std::string close = ClosestMatch(key, known);
    if (!close.empty()) msg += " (did you mean '" + close + "'?)";
    YamlView at(kv.first, file_, path_.empty() ? key : path_ + "." + key);
    throw at.Error(msg);
  }
}

std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string ClosestMatch(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = EditDistance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

}  // namespace clearance
