// libFuzzer harness: the query-string parsing of the map and samples endpoints (web/query.h),
// without a database. docs/ci.md, "Fuzzing".
//
// The input is a raw (still percent-encoded) query string. It is parsed as web/api.cc parses a
// map request (x, y, repeatable at=NAME:VALUE, limit, offset) and a samples request (verdict,
// limit, offset), and the helpers ParseId / ParseCount / ParseFinite / ParseName are fed its
// values. The documented failure is HttpError 400 with code bad_parameter or
// unknown_parameter; anything else thrown, a 400 with another code, or an accepted value that
// breaks the header's promise (a non-finite number, a name outside [A-Za-z0-9_]{1,128}, a page
// outside its bounds, a decoded control byte) is a finding, as are crashes and sanitizer reports.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include "web/api.h"
#include "web/http_error.h"
#include "web/query.h"

namespace {

using clearrig::web::HttpError;
using clearrig::web::Query;

[[noreturn]] void Finding(const std::string& what, std::string_view input) {
  std::fprintf(stderr, "fuzz_query: %s\n  query: %.*s\n", what.c_str(),
               static_cast<int>(input.size() > 2000 ? 2000 : input.size()), input.data());
  std::abort();
}

void CheckName(const std::string& n, std::string_view in) {
  if (n.empty() || n.size() > 128) Finding("ParseName accepted length " + std::to_string(n.size()), in);
  for (char ch : n) {
    const bool ok = (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') ||
                    (ch >= '0' && ch <= '9') || ch == '_';
    if (!ok) Finding("ParseName accepted a character outside [A-Za-z0-9_]", in);
  }
}

void CheckDecoded(const std::string& v, std::string_view in) {
  for (unsigned char ch : v) {
    if (ch < 0x20 || ch == 0x7f) Finding("a decoded value holds a control byte", in);
  }
}

void CheckPage(const clearrig::web::Page& p, std::int64_t max_limit, std::string_view in) {
  if (p.limit < 1 || p.limit > max_limit) Finding("page limit " + std::to_string(p.limit), in);
  if (p.offset < 0 || p.offset > 1000000000000LL) Finding("page offset " + std::to_string(p.offset), in);
}

// Runs `f`; an HttpError 400 with a documented code is fine, anything else a finding.
template <class F>
void Expect400(F&& f, std::string_view in) {
  try {
    f();
  } catch (const HttpError& e) {
    if (e.status() != 400 || (e.code() != "bad_parameter" && e.code() != "unknown_parameter")) {
      Finding("HttpError " + std::to_string(e.status()) + " " + e.code() + ": " + e.what(), in);
    }
  } catch (const std::exception& e) {
    Finding(std::string("undocumented exception: ") + e.what(), in);
  } catch (...) {
    Finding("non-std exception", in);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 8192) return -1;
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  Expect400([&] {
    const Query q = Query::Parse(in);
    // Every value the parser hands out is decoded and free of control bytes.
    for (const char* name : {"x", "y", "at", "limit", "offset", "verdict", "token", "base"}) {
      for (const auto& v : q.All(name)) CheckDecoded(v, in);
    }
    // The samples request.
    Expect400([&] {
      q.CheckAllowed({"verdict", "limit", "offset"});
      const std::string verdict = q.Optional("verdict", "fail");
      CheckDecoded(verdict, in);
      CheckPage(clearrig::web::ParsePage(q, clearrig::web::kDefaultSamplesLimit,
                                         clearrig::web::kMaxSamplesLimit), clearrig::web::kMaxSamplesLimit, in);
    }, in);
    // The map request, as web/api.cc reads it.
    Expect400([&] {
      q.CheckAllowed({"x", "y", "at", "limit", "offset"}, {"at"});
      const std::string x = clearrig::web::ParseName(q.Required("x"), "x");
      const std::string y = clearrig::web::ParseName(q.Required("y"), "y");
      CheckName(x, in);
      CheckName(y, in);
      for (const auto& a : q.All("at")) {
        const std::size_t colon = a.find(':');
        if (colon == std::string::npos) continue;
        CheckName(clearrig::web::ParseName(a.substr(0, colon), "at name"), in);
        const double v = clearrig::web::ParseFinite(a.substr(colon + 1), "at value");
        if (!std::isfinite(v)) Finding("ParseFinite accepted a non-finite value", in);
      }
      CheckPage(clearrig::web::ParsePage(q, clearrig::web::kDefaultMapLimit,
                                         clearrig::web::kMaxMapLimit), clearrig::web::kMaxMapLimit, in);
    }, in);
    // The scalar helpers on every value of a few names.
    for (const char* name : {"x", "y", "at", "limit", "offset", "base"}) {
      for (const auto& v : q.All(name)) {
        Expect400([&] {
          if (clearrig::web::ParseId(v, "id") < 1) Finding("ParseId accepted an id < 1", in);
        }, in);
        Expect400([&] {
          const std::int64_t c = clearrig::web::ParseCount(v, -5, 1000, "count");
          if (c < -5 || c > 1000) Finding("ParseCount out of [lo, hi]", in);
        }, in);
        Expect400([&] {
          if (!std::isfinite(clearrig::web::ParseFinite(v, "number"))) Finding("non-finite", in);
        }, in);
        Expect400([&] { CheckName(clearrig::web::ParseName(v, "name"), in); }, in);
        Expect400([&] { CheckDecoded(clearrig::web::PercentDecode(v, "value"), in); }, in);
      }
    }
  }, in);
  return 0;
}
