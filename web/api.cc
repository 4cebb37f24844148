#include "web/api.h"

#include <cstdint>
#include <cstdio>
#include <exception>
#include <map>
#include <stdexcept>

#include "web/assets.h"
#include "web/http_error.h"
#include "web/query.h"
#include "web/render.h"
#include "web/report.h"

namespace clearrig::web {
namespace {

using nlohmann::json;

constexpr const char* kJsonType = "application/json; charset=utf-8";
constexpr const char* kApiPrefix = "/api/v1";

// Splits "/a/b/c" into {"a","b","c"}; an empty segment (e.g. "//" or a trailing '/') is kept
// as "" so it fails to route instead of being silently merged.
std::vector<std::string> Split(const std::string& path) {
  std::vector<std::string> out;
  std::size_t pos = 1;
  while (pos <= path.size()) {
    std::size_t slash = path.find('/', pos);
    if (slash == std::string::npos) slash = path.size();
    out.push_back(path.substr(pos, slash - pos));
    pos = slash + 1;
  }
  return out;
}

// Rejects what a safe router never needs: dot segments, backslashes, control bytes.
void CheckPath(const std::string& path) {
  if (path.empty() || path[0] != '/') throw HttpError(400, "bad_path", "path must start with '/'");
  if (path.size() > 1024) throw HttpError(414, "uri_too_long", "path longer than 1024 bytes");
  for (char c : path) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f || c == '\\')
      throw HttpError(400, "bad_path", "path contains a control character or backslash");
  }
  for (const auto& seg : Split(path))
    if (seg == "." || seg == "..") throw HttpError(400, "bad_path", "path contains a dot segment");
}

[[noreturn]] void NotFound(const std::string& what) {
  throw HttpError(404, "not_found", what + " not found");
}

json Unwrap(std::optional<json> doc, const std::string& what) {
  if (!doc) NotFound(what);
  return std::move(*doc);
}

// A response whose body is JSON text already serialized (streamed by the data source).
Response JsonTextResponse(std::string text) {
  Response r;
  r.content_type = kJsonType;
  r.body = std::move(text);
  r.headers.emplace_back("Cache-Control", "no-store");
  return r;
}

Response JsonResponse(const json& doc) {
  return JsonTextResponse(doc.dump(-1, ' ', false, json::error_handler_t::replace));
}

// A view: an HTML fragment of web/report.h for the dashboard to insert.
Response HtmlResponse(std::string html) {
  Response r;
  r.content_type = "text/html; charset=utf-8";
  r.body = std::move(html);
  r.headers.emplace_back("Cache-Control", "no-store");
  return r;
}

// The plane of a map request (shared by the map document and the stage view).
struct MapArgs {
  std::string x, y, criterion;
  std::map<std::string, double> at;
};
MapArgs ParseMapArgs(const Query& q, bool axes_required) {
  MapArgs m;
  if (axes_required || q.Has("x") || q.Has("y")) {
    m.x = ParseName(q.Required("x"), "x");
    m.y = ParseName(q.Required("y"), "y");
    if (m.x == m.y) throw HttpError(400, "bad_parameter", "x and y must be different parameters");
  }
  if (q.Has("criterion")) m.criterion = ParseName(q.Required("criterion"), "criterion");
  const auto ats = q.All("at");
  if (ats.size() > kMaxAtValues) throw HttpError(400, "bad_parameter", "at: more than 32 values");
  for (const auto& a : ats) {
    const std::size_t colon = a.find(':');
    if (colon == std::string::npos) throw HttpError(400, "bad_parameter", "at: expected NAME:VALUE");
    const std::string name = ParseName(a.substr(0, colon), "at name");
    if (name == m.x || name == m.y) throw HttpError(400, "bad_parameter", "at: '" + name + "' is a map axis");
    if (!m.at.emplace(name, ParseFinite(a.substr(colon + 1), "at " + name)).second)
      throw HttpError(400, "bad_parameter", "at: '" + name + "' given twice");
  }
  return m;
}

// The stage document `mid` of a campaign document, or 404.
const json& StageOf(const json& campaign, std::int64_t mid, const std::string& what) {
  for (const json& st : render::At(campaign, "stages"))
    if (render::I(st, "id") == mid) return st;
  NotFound(what);
}

// A strong entity tag: 64-bit FNV-1a of `key` in hex, quoted.
std::string EntityTag(const std::string& key) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : key) h = (h ^ c) * 1099511628211ull;
  char buf[24];
  std::snprintf(buf, sizeof buf, "\"%016llx\"", static_cast<unsigned long long>(h));
  return buf;
}

// True when an If-None-Match value ("*" or a comma-separated list, weak tags allowed) names etag.
bool Matches(const std::string& if_none_match, const std::string& etag) {
  std::size_t pos = 0;
  while (pos < if_none_match.size()) {
    std::size_t end = if_none_match.find(',', pos);
    if (end == std::string::npos) end = if_none_match.size();
    std::string item = if_none_match.substr(pos, end - pos);
    const std::size_t a = item.find_first_not_of(" \t"), b = item.find_last_not_of(" \t");
    item = a == std::string::npos ? "" : item.substr(a, b - a + 1);
    if (item.compare(0, 2, "W/") == 0) item.erase(0, 2);
    if (item == "*" || item == etag) return true;
    pos = end + 1;
  }
  return false;
}

// Responses of a completed stage may be stored, but are revalidated on every use (a database
// file can be replaced under the same ids).
void CacheAsImmutable(Response& r, const std::string& etag) {
  for (auto& [name, value] : r.headers)
    if (name == "Cache-Control") value = "no-cache";
  r.headers.emplace_back("ETag", etag);
}

Response NotModified(const std::string& etag) {
  Response r;
  r.status = 304;
  r.content_type = kJsonType;
  r.headers.emplace_back("Cache-Control", "no-cache");
  r.headers.emplace_back("ETag", etag);
  return r;
}

// Constant-time comparison so a wrong token's length of matching prefix is not observable.
bool SameSecret(const std::string& a, const std::string& b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  const std::size_t n = b.size();
  for (std::size_t i = 0; i < n; ++i)
    diff |= static_cast<unsigned char>((i < a.size() ? a[i] : 0) ^ b[i]);
  return diff == 0;
}

}  // namespace

Api::Api(DataSource& data, std::string token, std::string version)
    : data_(data), token_(std::move(token)), version_(std::move(version)) {}

Response Api::ErrorResponse(int status, const std::string& code, const std::string& message) {
  Response r = JsonResponse(json{{"error", {{"code", code}, {"message", message}}}});
  r.status = status;
  if (status == 401) r.headers.emplace_back("WWW-Authenticate", "Bearer realm=\"clearrig\"");
  if (status == 405) r.headers.emplace_back("Allow", "GET, HEAD");
  return r;
}

Response Api::Handle(const Request& request) const {
  try {
    return Route(request);
  } catch (const HttpError& e) {
    return ErrorResponse(e.status(), e.code(), e.what());
  } catch (const std::invalid_argument& e) {
    return ErrorResponse(400, "bad_parameter", e.what());
  } catch (const std::exception& e) {
    return ErrorResponse(500, "internal", e.what());
  } catch (...) {
    return ErrorResponse(500, "internal", "unknown error");
  }
}

namespace {

// The value of cookie `name` in a Cookie header ("a=1; b=2"), or "" when absent.
std::string CookieValue(const std::string& header, const std::string& name) {
  std::size_t pos = 0;
  while (pos < header.size()) {
    std::size_t end = header.find(';', pos);
    if (end == std::string::npos) end = header.size();
    std::size_t b = pos;
    while (b < end && header[b] == ' ') ++b;
    const std::size_t eq = header.find('=', b);
    if (eq != std::string::npos && eq < end && header.compare(b, eq - b, name) == 0) return header.substr(eq + 1, end - eq - 1);
    pos = end + 1;
  }
  return "";
}

constexpr const char* kTokenCookie = "clearrig_token";

}  // namespace

void Api::CheckToken(const Request& request) const {
  if (token_.empty()) return;
  const std::string prefix = "Bearer ";
  const std::string& authorization = request.authorization;
  if (authorization.compare(0, prefix.size(), prefix) == 0 && SameSecret(authorization.substr(prefix.size()), token_))
    return;
  const std::string cookie = CookieValue(request.cookie, kTokenCookie);
  if (!cookie.empty() && SameSecret(cookie, token_)) return;
  throw HttpError(401, "unauthorized", "missing or wrong bearer token");
}

bool Api::IsLogin(const Request& request) const {
  if (token_.empty() || request.query.empty()) return false;
  const std::string prefix = kApiPrefix;
  if (request.path == prefix || request.path.compare(0, prefix.size() + 1, prefix + "/") == 0) return false;
  return Query::Parse(request.query).Has("token");
}

Response Api::Login(const Request& request) const {
  const Query q = Query::Parse(request.query);
  q.CheckAllowed({"token"});
  if (!SameSecret(q.Required("token"), token_)) throw HttpError(401, "unauthorized", "wrong token");
  CheckPath(request.path);
  Response r = JsonResponse(json{{"login", "ok"}, {"location", request.path}});
  r.status = 303;
  r.headers.emplace_back("Location", request.path);
  // HttpOnly: page scripts never see it; SameSite=Strict: other sites cannot send it.
  r.headers.emplace_back("Set-Cookie", std::string(kTokenCookie) + "=" + token_ + "; Path=/; HttpOnly; SameSite=Strict");
  r.headers.emplace_back("Cache-Control", "no-store");
  return r;
}

Response Api::Route(const Request& request) const {
  if (request.method != "GET" && request.method != "HEAD")
    throw HttpError(405, "method_not_allowed",
                    "method " + request.method.substr(0, 16) + " not allowed (read-only server)");
  if (IsLogin(request)) return Login(request);
  CheckToken(request);
  CheckPath(request.path);

  const std::string prefix = kApiPrefix;
  if (request.path == prefix || request.path.compare(0, prefix.size() + 1, prefix + "/") == 0) {
    std::vector<std::string> segs = Split(request.path);
    segs.erase(segs.begin(), segs.begin() + 2);  // "api", "v1"
    return RouteApi(segs, request);
  }

  const Asset* asset = FindAsset(request.path);
  if (asset == nullptr) NotFound("path '" + request.path.substr(0, 80) + "'");
  Query::Parse(request.query);  // still reject malformed encodings on static paths
  Response r;
  r.content_type = std::string(asset->content_type);
  r.body = std::string(asset->data);
  r.headers.emplace_back("Cache-Control", "no-cache");
  return r;
}

Response Api::RouteApi(const std::vector<std::string>& s, const Request& request) const {
  const Query q = Query::Parse(request.query);
  const std::size_t n = s.size();
  for (const auto& seg : s)
    if (seg.empty()) NotFound("endpoint");

  if (n == 1 && s[0] == "health") {
    q.CheckAllowed({});
    json doc = data_.Health();
    doc["version"] = version_;
    return JsonResponse(doc);
  }
  if ((n == 1 || (n == 2 && s[1] == "view")) && s[0] == "compare") {
    q.CheckAllowed({"base", "cand", "tolerance_area", "tolerance_probability", "allow_different",
                    "max_listed"});
    const std::int64_t base = ParseId(q.Required("base"), "base");
    const std::int64_t cand = ParseId(q.Required("cand"), "cand");
    CompareSettings cs;
    const auto fraction = [&](const char* name, double* out) {
      if (!q.Has(name)) return;
      *out = ParseFinite(q.Required(name), name);
      if (*out < 0.0 || *out > 1.0)
        throw HttpError(400, "bad_parameter", std::string(name) + ": expected a fraction in [0, 1]");
    };
    fraction("tolerance_area", &cs.tolerance_area);
    fraction("tolerance_probability", &cs.tolerance_probability);
    const std::string allow = q.Optional("allow_different", "false");
    if (allow != "true" && allow != "false")
      throw HttpError(400, "bad_parameter", "allow_different: expected true or false");
    cs.allow_different = allow == "true";
    if (q.Has("max_listed"))
      cs.max_listed = static_cast<int>(ParseCount(q.Required("max_listed"), 0, 100000, "max_listed"));
    json report = data_.Compare(base, cand, cs);
    return n == 2 ? HtmlResponse(CompareView(report)) : JsonResponse(report);
  }
  if (n >= 1 && s[0] == "campaigns") {
    if (n == 1) {
      q.CheckAllowed({"limit", "offset"});
      const Page p = ParsePage(q, kDefaultCampaignsLimit, kMaxCampaignsLimit);
      return JsonResponse(data_.ListCampaigns(p.limit, p.offset));
    }
    const std::int64_t cid = ParseId(s[1], "campaign id");
    if (n == 2) {
      q.CheckAllowed({});
      return JsonResponse(Unwrap(data_.Campaign(cid), "campaign " + std::to_string(cid)));
    }
    if (n == 3 && s[2] == "view") {
      q.CheckAllowed({});
      return HtmlResponse(CampaignView(data_, Unwrap(data_.Campaign(cid), "campaign " + std::to_string(cid))));
    }
    if (n == 5 && s[2] == "methods") {
      const std::int64_t mid = ParseId(s[3], "method id");
      const std::string what =
          "method " + std::to_string(mid) + " of campaign " + std::to_string(cid);
      const std::string& leaf = s[4];
      if (leaf == "map") {
        q.CheckAllowed({"x", "y", "at", "limit", "offset", "criterion"}, {"at"});
        const MapArgs m = ParseMapArgs(q, true);
        const std::string& x = m.x;
        const std::string& y = m.y;
        const std::map<std::string, double>& at = m.at;
        const Page p = ParsePage(q, kDefaultMapLimit, kMaxMapLimit);
        // A completed stage's map never changes: it gets an ETag (the stage's tag and the
        // normalized request), and a matching If-None-Match is answered 304 without a query.
        std::string etag;
        if (const auto tag = data_.CompletedStageTag(cid, mid)) {
          std::string key = *tag + "\nmap\n" + x + "\n" + y + "\n" + std::to_string(p.limit) +
                            "\n" + std::to_string(p.offset) + "\n" + m.criterion;
          for (const auto& [name, value] : at)
            key += "\n" + name + ":" + json(value).dump();
          etag = EntityTag(key);
          if (Matches(request.if_none_match, etag)) return NotModified(etag);
        }
        std::optional<std::string> text = data_.MapSliceText(cid, mid, x, y, at, p.limit, p.offset, m.criterion);
        if (!text) NotFound(what);
        Response r = JsonTextResponse(std::move(*text));
        if (!etag.empty()) CacheAsImmutable(r, etag);
        return r;
      }
      if (leaf == "probabilities") {
        q.CheckAllowed({});
        return JsonResponse(Unwrap(data_.Probabilities(cid, mid), what));
      }
      if (leaf == "samples") {
        q.CheckAllowed({"verdict", "limit", "offset"});
        const std::string verdict = q.Optional("verdict", "fail");
        if (verdict != "fail" && verdict != "pass" && verdict != "all")
          throw HttpError(400, "bad_parameter", "verdict: expected fail, pass or all");
        const Page p = ParsePage(q, kDefaultSamplesLimit, kMaxSamplesLimit);
        return JsonResponse(Unwrap(data_.Samples(cid, mid, verdict, p.limit, p.offset), what));
      }
      if (leaf == "hil-runs") {
        q.CheckAllowed({"limit", "offset"});
        const Page p = ParsePage(q, kDefaultHilRunsLimit, kMaxHilRunsLimit);
        return JsonResponse(Unwrap(data_.HilRuns(cid, mid, p.limit, p.offset), what));
      }
      if (leaf == "mu") {
        q.CheckAllowed({});
        return JsonResponse(Unwrap(data_.Mu(cid, mid), what));
      }
      if (leaf == "view") {
        q.CheckAllowed({"x", "y", "at", "criterion"}, {"at"});
        const MapArgs m = ParseMapArgs(q, false);
        const json c = Unwrap(data_.Campaign(cid), "campaign " + std::to_string(cid));
        StageViewOptions o;
        o.x = m.x;
        o.y = m.y;
        o.at = m.at;
        if (q.Has("criterion")) o.criteria = {m.criterion};
        const json& stage = StageOf(c, mid, what);
        // The view checks what the map would: its axes and criterion belong to the stage.
        const auto has = [](const json& list, const std::string& name, bool named) {
          for (const json& e : list)
            if ((named ? render::S(e, "name") : (e.is_string() ? e.get<std::string>() : "")) == name) return true;
          return false;
        };
        for (const std::string* axis : {&m.x, &m.y})
          if (!axis->empty() && !has(render::At(stage, "parameters"), *axis, true))
            throw HttpError(400, "bad_parameter", "'" + *axis + "' is not a parameter of " + what);
        for (const auto& [name, value] : m.at)
          if (!has(render::At(stage, "parameters"), name, true))
            throw HttpError(400, "bad_parameter", "at: '" + name + "' is not a parameter of " + what);
        if (!m.criterion.empty() && !has(render::At(stage, "criteria"), m.criterion, false))
          throw HttpError(400, "bad_parameter", "criterion: '" + m.criterion + "' is not a criterion of " + what);
        return HtmlResponse(StageView(data_, c, stage, o));
      }
      if (leaf == "mu-view") {
        q.CheckAllowed({"design_point"});
        const std::string dp = q.Required("design_point");
        if (dp.size() > 256) throw HttpError(400, "bad_parameter", "design_point: longer than 256 bytes");
        return HtmlResponse(MuCurvesView(Unwrap(data_.Mu(cid, mid), what), dp));
      }
    }
  }
  if ((n == 2 || (n == 3 && s[2] == "view")) && s[0] == "hil-runs") {
    const std::int64_t id = ParseId(s[1], "hil run id");
    q.CheckAllowed({});
    json run = Unwrap(data_.HilRun(id), "hil run " + std::to_string(id));
    return n == 3 ? HtmlResponse(HilRunView(run)) : JsonResponse(run);
  }
  NotFound("endpoint");
}

json DataSource::Compare(std::int64_t /*baseline*/, std::int64_t /*candidate*/,
                        const CompareSettings& /*settings*/) {
  throw HttpError(404, "not_found", "this data source holds no stored runs to compare");
}

}  // namespace clearrig::web
