#pragma once
// The HTTP API and the dashboard as a pure function of a request: routing, authentication,
// parameter validation and the one place where errors become the JSON body of DESIGN.md
// ({"error":{"code":"...","message":"..."}}). Knows nothing about sockets; Server (web/server.h)
// feeds it requests from CivetWeb.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "web/data_source.h"

namespace clearrig::web {

/// Hard upper limits of every paginated list (a larger `limit` is a 400).
inline constexpr std::int64_t kMaxCampaignsLimit = 500;   ///< campaigns per page
inline constexpr std::int64_t kDefaultCampaignsLimit = 50;
inline constexpr std::int64_t kMaxMapLimit = 10000;       ///< map boxes/cells per page
inline constexpr std::int64_t kDefaultMapLimit = 10000;
inline constexpr std::int64_t kMaxSamplesLimit = 1000;    ///< samples per page
inline constexpr std::int64_t kDefaultSamplesLimit = 100;
inline constexpr std::int64_t kMaxHilRunsLimit = 1000;    ///< HIL runs per page
inline constexpr std::int64_t kDefaultHilRunsLimit = 100;
inline constexpr std::size_t kMaxAtValues = 32;           ///< `at=` slice values per request

/// One request as the API sees it.
struct Request {
  std::string method;         ///< "GET", "HEAD", ...
  std::string path;           ///< decoded path without the query, e.g. "/api/v1/campaigns"
  std::string query;          ///< raw query string after '?', still percent-encoded ("" if none)
  std::string authorization;  ///< value of the Authorization header ("" if absent)
  std::string if_none_match;  ///< value of the If-None-Match header ("" if absent)
  std::string cookie;         ///< value of the Cookie header ("" if absent)
};

/// One response. The body is sent for GET only; HEAD gets the same headers with no body.
struct Response {
  int status = 200;                 ///< HTTP status
  std::string content_type;         ///< e.g. "application/json"
  std::string body;                 ///< payload
  std::vector<std::pair<std::string, std::string>> headers;  ///< extra headers (Allow, ...)
};

/// Router over a DataSource. Thread-safe when the DataSource is. Not copyable.
class Api {
 public:
  /// `token` empty = no authentication; otherwise every request must carry
  /// "Authorization: Bearer <token>" or the cookie `clearrig_token=<token>`, which a browser
  /// gets from a one-time `GET /?token=<token>` (303 to the same path without the query).
  /// `data` must outlive the Api.
  Api(DataSource& data, std::string token, std::string version);
  Api(const Api&) = delete;
  Api& operator=(const Api&) = delete;

  /// Answers one request; never throws (every failure becomes an error Response).
  Response Handle(const Request& request) const;

  /// The JSON error response: the only place the error body is built. Used for API errors and
  /// for errors CivetWeb raises itself (oversized or malformed requests, timeouts).
  static Response ErrorResponse(int status, const std::string& code, const std::string& message);

 private:
  Response Route(const Request& request) const;
  Response RouteApi(const std::vector<std::string>& segments, const Request& request) const;
  void CheckToken(const Request& request) const;  // throws HttpError 401
  // Browser login: GET <static path>?token=T sets the token cookie (303), or 401.
  bool IsLogin(const Request& request) const;
  Response Login(const Request& request) const;

  DataSource& data_;
  std::string token_;
  std::string version_;
};

}  // namespace clearrig::web
