#pragma once
// The embedded HTTP server (CivetWeb): the read-only JSON API of DESIGN.md under /api/v1 and the
// dashboard page at /, over a ClearRig SQLite database opened read-only (WAL readers, so a
// campaign that is still being written is read consistently).
//
// How the CLI uses it (`clearance serve` and `clearance run --serve`):
//   clearrig::web::ServerOptions o;  o.listen = "127.0.0.1:8080";  o.db_path = db;
//   std::atomic<bool> stop{false};   // set from a SIGINT/SIGTERM handler or when the run ends
//   int code = clearrig::web::ServeForever(o, stop, std::cout);  // prints the URL, blocks
// or, to serve next to other work in the same process:
//   clearrig::web::Server s(o);  s.Start();  std::cout << s.url();  ...  s.Stop();

#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>

#include "web/data_source.h"

struct mg_context;

namespace clearrig::web {

class Api;

/// Server configuration (a plain struct; Server applies it).
struct ServerOptions {
  std::string listen = "127.0.0.1:8080";  ///< HOST:PORT; HOST an IPv4 literal, "localhost" or
                                          ///< "[::1]"; PORT 0 picks a free port (see port())
  std::string db_path;                    ///< SQLite file written by `clearance run`
  std::string token;      ///< bearer token; required when HOST is not loopback ("" = none)
  int threads = 16;       ///< worker threads (1..64): CivetWeb holds one per open connection,
                          ///< and a browser opens up to 6 (docs/api.md "Conventions")
  int request_timeout_ms = 10000;         ///< per-request read/write timeout (ms, 100..600000)
  std::int64_t max_request_size = 16384;  ///< largest request line + headers (bytes, 1 KiB..1 MiB)
  std::string version;    ///< version string reported by /api/v1/health ("" = build version)
  std::string tls_cert;   ///< PEM certificate (chain): serve HTTPS (with tls_key)
  std::string tls_key;    ///< PEM private key of tls_cert
  /// Off loopback a token and TLS are required; true allows plain HTTP there (token still required).
  bool insecure = false;
};

/// True for a loopback host: 127.0.0.0/8, "localhost" or "[::1]".
bool IsLoopbackHost(const std::string& host);

/// A running (or stopped) server. Not copyable or movable; Stop() is called by the destructor.
class Server {
 public:
  /// Serves the database at options.db_path (opened on Start()).
  explicit Server(ServerOptions options);
  /// Serves `data` instead of opening options.db_path (tests, or a caller that owns the data).
  Server(ServerOptions options, std::shared_ptr<DataSource> data);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// Validates the options, opens the database read-only and starts listening. Throws
  /// std::invalid_argument for bad options (naming the field, e.g. a non-loopback listen address
  /// without a token) and std::runtime_error when the database cannot be opened or the address
  /// cannot be bound. Calling Start() on a running server throws std::logic_error.
  void Start();
  /// Stops listening and waits for in-flight requests. Idempotent; never throws.
  void Stop();
  /// True between a successful Start() and Stop().
  bool running() const { return ctx_ != nullptr; }
  /// The bound TCP port (the real one when options.listen asked for port 0); 0 when not running.
  int port() const { return port_; }
  /// "http://HOST:PORT/" of the running server.
  std::string url() const;
  /// The options as given.
  const ServerOptions& options() const { return options_; }

 private:
  ServerOptions options_;
  std::shared_ptr<DataSource> data_;
  std::unique_ptr<Api> api_;
  mg_context* ctx_ = nullptr;
  std::string tls_pem_;  // key + certificate in one private file, as CivetWeb reads them (removed on Stop)
  int port_ = 0;
  std::string host_;
};

/// Starts a Server, writes "serving http://HOST:PORT/" to `out`, blocks until `stop` becomes true
/// (polled every 100 ms), then stops. Returns 0 after a clean stop, 2 for bad options
/// (std::invalid_argument) and 1 for any other failure; the error is written to std::cerr.
int ServeForever(const ServerOptions& options, std::atomic<bool>& stop, std::ostream& out);

}  // namespace clearrig::web
