#include "web/query.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "web/http_error.h"

namespace clearrig::web {
namespace {

constexpr std::size_t kMaxPairs = 64;
constexpr std::size_t kMaxNameLength = 128;
constexpr std::size_t kMaxNumberLength = 64;

[[noreturn]] void Bad(const std::string& what, const std::string& why) {
  throw HttpError(400, "bad_parameter", what + ": " + why);
}

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Shortens user input quoted in an error message (and keeps it printable).
std::string Quote(std::string_view s) {
  std::string out = "'";
  for (std::size_t i = 0; i < s.size() && i < 40; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (s.size() > 40) out += "...";
  return out + "'";
}

}  // namespace

std::string PercentDecode(std::string_view s, const std::string& what) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    char c = s[i];
    if (c == '+') {
      c = ' ';
    } else if (c == '%') {
      if (i + 2 >= s.size()) Bad(what, "truncated percent escape");
      const int hi = HexValue(s[i + 1]);
      const int lo = HexValue(s[i + 2]);
      if (hi < 0 || lo < 0) Bad(what, "malformed percent escape");
      c = static_cast<char>(hi * 16 + lo);
      i += 2;
    }
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) Bad(what, "control character");
    out += c;
  }
  return out;
}

Query Query::Parse(std::string_view raw) {
  Query q;
  std::size_t pairs = 0;
  std::size_t pos = 0;
  while (pos <= raw.size() && !raw.empty()) {
    std::size_t amp = raw.find('&', pos);
    if (amp == std::string_view::npos) amp = raw.size();
    const std::string_view pair = raw.substr(pos, amp - pos);
    pos = amp + 1;
    if (pair.empty()) {
      if (amp == raw.size()) break;
      continue;
    }
    if (++pairs > kMaxPairs) Bad("query", "more than 64 parameters");
    const std::size_t eq = pair.find('=');
    const std::string name = PercentDecode(pair.substr(0, eq), "query parameter name");
    if (name.empty()) Bad("query", "empty parameter name");
    const std::string value =
        eq == std::string_view::npos ? std::string() : PercentDecode(pair.substr(eq + 1), name);
    q.values_[name].push_back(value);
    if (amp == raw.size()) break;
  }
  return q;
}

void Query::CheckAllowed(const std::set<std::string>& allowed,
                         const std::set<std::string>& repeatable) const {
  for (const auto& [name, vals] : values_) {
    if (allowed.count(name) == 0) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw HttpError(400, "unknown_parameter",
                      "unknown query parameter " + Quote(name) +
                          (list.empty() ? " (this endpoint takes none)" : " (allowed: " + list + ")"));
    }
    if (vals.size() > 1 && repeatable.count(name) == 0)
      Bad(name, "given more than once");
  }
}

const std::string& Query::Required(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) Bad(name, "required parameter missing");
  return it->second.front();
}

std::string Query::Optional(const std::string& name, const std::string& fallback) const {
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second.front();
}

std::vector<std::string> Query::All(const std::string& name) const {
  const auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

std::int64_t ParseId(std::string_view s, const std::string& what) {
  if (s.empty()) Bad(what, "empty id");
  if (s.size() > 19) Bad(what, Quote(s) + " is not a positive 64-bit integer");
  std::int64_t v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') Bad(what, Quote(s) + " is not a positive integer");
    const int d = c - '0';
    if (v > (std::numeric_limits<std::int64_t>::max() - d) / 10)
      Bad(what, Quote(s) + " exceeds the 64-bit range");
    v = v * 10 + d;
  }
  if (s.size() > 1 && s[0] == '0') Bad(what, Quote(s) + " has a leading zero");
  if (v <= 0) Bad(what, "ids start at 1");
  return v;
}

std::string ParseName(std::string_view s, const std::string& what) {
  if (s.empty()) Bad(what, "empty name");
  if (s.size() > kMaxNameLength) Bad(what, "name longer than 128 characters");
  for (char c : s) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '_';
    if (!ok) Bad(what, Quote(s) + " is not a name ([A-Za-z0-9_]+)");
  }
  return std::string(s);
}

double ParseFinite(std::string_view s, const std::string& what) {
  if (s.empty() || s.size() > kMaxNumberLength) Bad(what, "expected a finite number");
  for (char c : s) {
    const bool ok = (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' ||
                    c == 'E';
    if (!ok) Bad(what, Quote(s) + " is not a finite decimal number");
  }
  const std::string text(s);
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v))
    Bad(what, Quote(s) + " is not a finite decimal number");
  return v;
}

std::int64_t ParseCount(std::string_view s, std::int64_t lo, std::int64_t hi,
                        const std::string& what) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (s.empty() || s.size() > 19) Bad(what, "expected an integer in " + range);
  std::int64_t v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') Bad(what, Quote(s) + " is not an integer in " + range);
    const int d = c - '0';
    if (v > (std::numeric_limits<std::int64_t>::max() - d) / 10)
      Bad(what, Quote(s) + " is outside " + range);
    v = v * 10 + d;
  }
  if (v < lo || v > hi) Bad(what, Quote(s) + " is outside " + range);
  return v;
}

Page ParsePage(const Query& q, std::int64_t default_limit, std::int64_t max_limit) {
  Page p;
  p.limit = q.Has("limit") ? ParseCount(q.Required("limit"), 1, max_limit, "limit") : default_limit;
  p.offset = q.Has("offset") ? ParseCount(q.Required("offset"), 0, 1000000000000LL, "offset") : 0;
  return p;
}

}  // namespace clearrig::web
