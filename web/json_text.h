#pragma once
// Appends JSON text straight to a std::string, for responses too large to build as a
// nlohmann::json document first (internal to web/). The text reads like nlohmann::json::dump():
// numbers are the shortest decimal that round-trips (std::to_chars) laid out as dump lays them
// out ("1.0", "0.0001", "1e-05", "1e+16"), non-finite numbers are null, and strings are escaped
// as dump escapes them (the rare string that needs escaping goes through nlohmann itself).
// The caller writes the punctuation and the keys.

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace clearrig::web {

/// Appends the integer v.
inline void AppendInt(std::string& out, std::int64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

/// Appends v as a JSON number (shortest round-trip digits, nlohmann's layout), or null when v
/// is not finite.
inline void AppendNumber(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  if (v == 0.0) {
    out += std::signbit(v) ? "-0.0" : "0.0";
    return;
  }
  // Shortest digits in scientific form: [-]d[.ddd]e(+|-)XX.
  char sci[40];
  const auto r = std::to_chars(sci, sci + sizeof sci, v, std::chars_format::scientific);
  const char* p = sci;
  if (*p == '-') {
    out += '-';
    ++p;
  }
  char digits[24];
  int k = 0;
  for (; p < r.ptr && *p != 'e'; ++p)
    if (*p != '.') digits[k++] = *p;
  int exp10 = 0;
  std::from_chars(p + 1 + (p[1] == '+' ? 1 : 0), r.ptr, exp10);
  // As nlohmann's format_buffer: n is the position of the decimal point after the first digit
  // string; decimal notation for -4 < n <= 15, exponent notation otherwise.
  const int n = exp10 + 1;
  constexpr int kMinExp = -4, kMaxExp = 15;
  if (k <= n && n <= kMaxExp) {
    out.append(digits, static_cast<std::size_t>(k));
    out.append(static_cast<std::size_t>(n - k), '0');
    out += ".0";
  } else if (0 < n && n <= kMaxExp) {
    out.append(digits, static_cast<std::size_t>(n));
    out += '.';
    out.append(digits + n, static_cast<std::size_t>(k - n));
  } else if (kMinExp < n && n <= 0) {
    out += "0.";
    out.append(static_cast<std::size_t>(-n), '0');
    out.append(digits, static_cast<std::size_t>(k));
  } else {
    out += digits[0];
    if (k > 1) {
      out += '.';
      out.append(digits + 1, static_cast<std::size_t>(k - 1));
    }
    const int e = n - 1;
    out += e < 0 ? "e-" : "e+";
    const int a = e < 0 ? -e : e;
    if (a < 10) out += '0';
    AppendInt(out, a);
  }
}

/// Appends s as a quoted JSON string, escaped as nlohmann::json::dump escapes it (invalid UTF-8
/// replaced by U+FFFD).
inline void AppendString(std::string& out, std::string_view s) {
  bool plain = true;
  for (unsigned char c : s) plain = plain && c >= 0x20 && c < 0x7f && c != '"' && c != '\\';
  if (!plain) {
    out += nlohmann::json(std::string(s)).dump(-1, ' ', false,
                                               nlohmann::json::error_handler_t::replace);
    return;
  }
  out += '"';
  out.append(s);
  out += '"';
}

}  // namespace clearrig::web
