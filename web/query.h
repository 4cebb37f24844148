#pragma once
// Strict parsing of request query strings and path segments. Every function throws HttpError
// (status 400, code "bad_parameter" or "unknown_parameter") with a message naming the parameter;
// nothing here touches the database.

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace clearrig::web {

/// A parsed query string: each name with its decoded values, in order of appearance.
class Query {
 public:
  /// Parses a raw (still percent-encoded) query string such as "x=a&y=b&at=c%3A1". Rejects
  /// malformed percent escapes, control characters, empty names and more than 64 pairs.
  static Query Parse(std::string_view raw);

  /// Throws HttpError 400 "unknown_parameter" if a name not in `allowed` is present, and 400
  /// "bad_parameter" if a name outside `repeatable` occurs more than once.
  void CheckAllowed(const std::set<std::string>& allowed,
                    const std::set<std::string>& repeatable = {}) const;

  /// True when the parameter is present (with any value).
  bool Has(const std::string& name) const { return values_.count(name) != 0; }
  /// The single value of `name`; throws HttpError 400 when absent.
  const std::string& Required(const std::string& name) const;
  /// The single value of `name`, or `fallback` when absent.
  std::string Optional(const std::string& name, const std::string& fallback) const;
  /// Every value of `name` (empty when absent).
  std::vector<std::string> All(const std::string& name) const;

 private:
  std::map<std::string, std::vector<std::string>> values_;
};

/// Percent-decodes `s` ('+' becomes a space). Throws HttpError 400 on a malformed escape, on a
/// NUL or control byte after decoding.
std::string PercentDecode(std::string_view s, const std::string& what);

/// A positive integer id within int64 (decimal digits only, no sign, no leading zero).
/// Throws HttpError 400 naming `what`.
std::int64_t ParseId(std::string_view s, const std::string& what);

/// An identifier [A-Za-z0-9_]+ of at most 128 characters. Throws HttpError 400 naming `what`.
std::string ParseName(std::string_view s, const std::string& what);

/// A finite decimal number (strtod syntax without hex, inf or nan). Throws HttpError 400.
double ParseFinite(std::string_view s, const std::string& what);

/// A count in [lo, hi] (decimal digits only). Throws HttpError 400 naming the bounds.
std::int64_t ParseCount(std::string_view s, std::int64_t lo, std::int64_t hi,
                        const std::string& what);

/// Pagination read from "limit" and "offset": limit in [1, max_limit] (default
/// `default_limit`), offset in [0, 10^12] (default 0).
struct Page {
  std::int64_t limit = 0;   ///< rows to return
  std::int64_t offset = 0;  ///< rows to skip
};
/// Reads a Page from `q`; throws HttpError 400.
Page ParsePage(const Query& q, std::int64_t default_limit, std::int64_t max_limit);

}  // namespace clearrig::web
