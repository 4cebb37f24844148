#pragma once
// The one exception type the HTTP layer throws for a request it rejects. Api::Handle() turns it
// (and any other exception) into the JSON error body of DESIGN.md in exactly one place.

#include <stdexcept>
#include <string>

namespace clearrig::web {

/// A request the server refuses: HTTP status (400, 401, 404, 405, 413, ...), a stable machine
/// code ("bad_parameter", "not_found", ...) and a human message naming the offending input.
class HttpError : public std::runtime_error {
 public:
  /// Builds the error; `status` is the HTTP status code sent to the client.
  HttpError(int status, std::string code, const std::string& message)
      : std::runtime_error(message), status_(status), code_(std::move(code)) {}

  /// HTTP status code.
  int status() const { return status_; }
  /// Machine-readable error code.
  const std::string& code() const { return code_; }

 private:
  int status_;
  std::string code_;
};

}  // namespace clearrig::web
