#include "web/server.h"

#include <arpa/inet.h>
#include <dlfcn.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <civetweb.h>

#include "web/api.h"
#include "db/sqlite_util.h"
#include "web/reader_pool.h"

#ifndef CLEARRIG_VERSION
#define CLEARRIG_VERSION "unknown"
#endif

namespace clearrig::web {
namespace {

struct ListenAddress {
  std::string host;   // as shown in URLs: "127.0.0.1", "[::1]"
  std::string spec;   // CivetWeb listening_ports entry
  bool loopback = false;
};

ListenAddress ParseListen(const std::string& listen) {
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument("listen: '" + listen + "' " + why +
                                 " (expected HOST:PORT, e.g. 127.0.0.1:8080)");
  };
  const std::size_t colon = listen.rfind(':');
  if (colon == std::string::npos || colon == 0) throw bad("has no host");
  std::string host = listen.substr(0, colon);
  const std::string port_text = listen.substr(colon + 1);
  if (port_text.empty() || port_text.size() > 5 ||
      port_text.find_first_not_of("0123456789") != std::string::npos || std::stoi(port_text) > 65535)
    throw bad("has no valid port (0..65535)");
  ListenAddress a;
  if (host == "localhost") host = "127.0.0.1";
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') {
    in6_addr addr6{};
    if (inet_pton(AF_INET6, host.substr(1, host.size() - 2).c_str(), &addr6) != 1)
      throw bad("has an invalid IPv6 address");
  } else {
    in_addr addr4{};
    if (inet_pton(AF_INET, host.c_str(), &addr4) != 1)
      throw bad("host must be an IP address literal or localhost");
  }
  a.host = host;
  a.spec = host + ":" + port_text;
  a.loopback = IsLoopbackHost(host);
  return a;
}

void Send(mg_connection* conn, const Response& r, bool with_body) {
  mg_response_header_start(conn, r.status);
  mg_response_header_add(conn, "Content-Type", r.content_type.c_str(), -1);
  const std::string length = std::to_string(r.body.size());
  if (r.status != 304)  // a 304 has no body, and no length of its own
    mg_response_header_add(conn, "Content-Length", length.c_str(), -1);
  mg_response_header_add(conn, "X-Content-Type-Options", "nosniff", -1);
  mg_response_header_add(conn, "Referrer-Policy", "no-referrer", -1);
  mg_response_header_add(conn, "X-Frame-Options", "DENY", -1);
  mg_response_header_add(conn, "Content-Security-Policy",
                         "default-src 'self'; img-src 'self' data:; frame-ancestors 'none'", -1);
  for (const auto& [name, value] : r.headers)
    mg_response_header_add(conn, name.c_str(), value.c_str(), -1);
  mg_response_header_send(conn);
  if (with_body && !r.body.empty()) mg_write(conn, r.body.data(), r.body.size());
}

int HandleRequest(mg_connection* conn, void* cbdata) {
  const Api& api = *static_cast<const Api*>(cbdata);
  const mg_request_info* info = mg_get_request_info(conn);
  Request req;
  req.method = info->request_method ? info->request_method : "";
  // local_uri_raw is the decoded path before CivetWeb's own dot-segment clean-up, so the Api
  // sees (and rejects) traversal attempts instead of a silently rewritten path.
  const char* path = info->local_uri_raw ? info->local_uri_raw : info->local_uri;
  req.path = path ? path : "";
  req.query = info->query_string ? info->query_string : "";
  const char* auth = mg_get_header(conn, "Authorization");
  req.authorization = auth ? auth : "";
  const char* cookie = mg_get_header(conn, "Cookie");
  req.cookie = cookie ? std::string(cookie).substr(0, 4096) : "";
  const char* inm = mg_get_header(conn, "If-None-Match");
  req.if_none_match = inm ? std::string(inm).substr(0, 1024) : "";
  const Response r = api.Handle(req);
  Send(conn, r, req.method != "HEAD");
  return r.status;
}

// Errors CivetWeb raises itself (oversized headers, malformed request lines, timeouts) get the
// same JSON body, built by Api::ErrorResponse.
int HandleCivetError(mg_connection* conn, int status, const char* message) {
  std::string code = "http_" + std::to_string(status);
  if (status == 413 || status == 431) code = "request_too_large";
  if (status == 400) code = "bad_request";
  if (status == 405) code = "method_not_allowed";
  if (status == 404) code = "not_found";
  const Response r = Api::ErrorResponse(status, code, message ? message : "request rejected");
  const mg_request_info* info = mg_get_request_info(conn);
  const bool head = info && info->request_method && std::strcmp(info->request_method, "HEAD") == 0;
  Send(conn, r, !head);
  return 0;
}

int QuietLog(const mg_connection*, const char*) { return 1; }

std::once_flag g_library_once;

}  // namespace

bool IsLoopbackHost(const std::string& host) {
  if (host == "localhost" || host == "[::1]" || host == "::1") return true;
  in_addr addr4{};
  if (inet_pton(AF_INET, host.c_str(), &addr4) != 1) return false;
  return (ntohl(addr4.s_addr) >> 24) == 127;
}

Server::Server(ServerOptions options) : options_(std::move(options)) {}

Server::Server(ServerOptions options, std::shared_ptr<DataSource> data)
    : options_(std::move(options)), data_(std::move(data)) {}

Server::~Server() { Stop(); }

std::string Server::url() const {
  return std::string(options_.tls_cert.empty() ? "http://" : "https://") + host_ + ":" + std::to_string(port_) + "/";
}

void Server::Start() {
  if (ctx_ != nullptr) throw std::logic_error("Server::Start: already running");
  const ListenAddress addr = ParseListen(options_.listen);
  if (!addr.loopback && options_.token.empty())
    throw std::invalid_argument("token: listening on non-loopback address '" + options_.listen +
                                "' requires a bearer token (--token)");
  const bool tls = !options_.tls_cert.empty() || !options_.tls_key.empty();
  if (tls && (options_.tls_cert.empty() || options_.tls_key.empty()))
    throw std::invalid_argument("tls: --tls-cert and --tls-key go together");
  if (!addr.loopback && !tls && !options_.insecure)
    throw std::invalid_argument("tls: listening on non-loopback address '" + options_.listen +
                                "' requires TLS (--tls-cert FILE --tls-key FILE) or an explicit --insecure");
  if (!options_.token.empty() &&
      (options_.token.size() < 8 || options_.token.find_first_of(" \t\r\n") != std::string::npos))
    throw std::invalid_argument("token: must be at least 8 characters without whitespace");
  if (options_.threads < 1 || options_.threads > 64)
    throw std::invalid_argument("threads: must be in 1..64");
  if (options_.request_timeout_ms < 100 || options_.request_timeout_ms > 600000)
    throw std::invalid_argument("request_timeout_ms: must be in 100..600000");
  if (options_.max_request_size < 1024 || options_.max_request_size > (1 << 20))
    throw std::invalid_argument("max_request_size: must be in 1024..1048576 bytes");

  if (!data_) {
    if (options_.db_path.empty()) throw std::invalid_argument("db_path: no database given");
    try {
      data_ = MakeReaderPool(options_.db_path, static_cast<std::size_t>(options_.threads));
    } catch (const db::CorruptError& e) {
      // Served anyway: every API request answers 500 naming the damage (the dashboard shows it).
      std::cerr << "serve: " << e.what() << "; every API request answers HTTP 500 (damaged_database)\n";
      data_ = MakeDamagedSource(e.what());
    }
  }
  api_ = std::make_unique<Api>(*data_, options_.token,
                               options_.version.empty() ? CLEARRIG_VERSION : options_.version);

  std::call_once(g_library_once, [] { mg_init_library(0); });
  std::string spec = addr.spec;
  if (tls) {
    // CivetWeb (1.15, OpenSSL loaded at run time) reads key and certificate from one file.
    static std::once_flag tls_once;
    static std::string shim_error;
    std::call_once(tls_once, [] {
      // Before CivetWeb's dlopen("libssl.so"): web/tls_shim/ssl_shim.cc says why.
      std::string path = CLEARRIG_SSL_SHIM;
      if (::access(path.c_str(), R_OK) != 0) {  // an installed binary: the shim next to it
        char exe[4096] = {};
        const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof(exe) - 1);
        std::string dir = n > 0 ? std::string(exe, static_cast<std::size_t>(n)) : std::string();
        dir = dir.substr(0, dir.rfind('/') + 1);
        path = dir + "libclearrig_ssl_shim.so";
      }
      if (::dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL) == nullptr) {
        const char* e = ::dlerror();
        shim_error = path + ": " + (e != nullptr ? e : "cannot load");
        return;
      }
      mg_init_library(MG_FEATURES_TLS);
    });
    if (!shim_error.empty()) throw std::runtime_error("tls: cannot load the OpenSSL 3 shim " + shim_error);
    if (mg_check_feature(MG_FEATURES_TLS) == 0) throw std::runtime_error("tls: this CivetWeb has no TLS support");
    std::string pem;
    for (const std::string* f : {&options_.tls_key, &options_.tls_cert}) {
      std::ifstream in(*f);
      if (!in) throw std::invalid_argument("tls: cannot read '" + *f + "'");
      std::stringstream ss;
      ss << in.rdbuf();
      if (ss.str().find("-----BEGIN") == std::string::npos) throw std::invalid_argument("tls: '" + *f + "' is not PEM");
      pem += ss.str() + "\n";
    }
    char path[] = "/tmp/clearrig-tls-XXXXXX";
    const int fd = ::mkstemp(path);  // mode 0600
    if (fd < 0) throw std::runtime_error("tls: cannot create a private key file in /tmp");
    const bool written = ::write(fd, pem.data(), pem.size()) == static_cast<ssize_t>(pem.size());
    ::close(fd);
    tls_pem_ = path;
    if (!written) {
      ::unlink(path);
      throw std::runtime_error("tls: cannot write " + tls_pem_);
    }
    spec += "s";
  }
  const std::string threads = std::to_string(options_.threads);
  const std::string timeout = std::to_string(options_.request_timeout_ms);
  const std::string max_size = std::to_string(options_.max_request_size);
  // No document_root: CivetWeb serves no file; every request goes to HandleRequest.
  const char* config[] = {"listening_ports",    spec.c_str(),
                          "num_threads",        threads.c_str(),
                          "request_timeout_ms", timeout.c_str(),
                          "max_request_size",   max_size.c_str(),
                          "enable_keep_alive",  "yes",
                          // An idle keep-alive connection holds a worker thread: a browser's
                          // seventh request waited this long for one (the dashboard, 5 s).
                          "keep_alive_timeout_ms", "1000",
                          "decode_url",         "yes",
                          // Headers and body go out in two writes; without TCP_NODELAY, Nagle
                          // plus delayed ACK stalls every keep-alive response by ~40 ms.
                          "tcp_nodelay",        "1",
                          // Plain HTTP: the list ends here (CivetWeb stops at the first null name).
                          tls ? "ssl_certificate" : nullptr, tls_pem_.c_str(),
                          "ssl_protocol_version", "4",  // TLS 1.2 and later only
                          nullptr};
  mg_callbacks callbacks{};
  callbacks.http_error = HandleCivetError;
  callbacks.log_message = QuietLog;
  char error_text[256] = {0};
  unsigned error_code = 0;
  mg_error_data error{&error_code, error_text, sizeof(error_text)};
  mg_init_data init{&callbacks, nullptr, config};
  ctx_ = mg_start2(&init, &error);
  if (ctx_ == nullptr) {
    api_.reset();
    if (!tls_pem_.empty()) ::unlink(tls_pem_.c_str());
    tls_pem_.clear();
    throw std::runtime_error("listen: cannot serve on '" + options_.listen + "': " +
                             (error_text[0] ? error_text : "CivetWeb failed to start"));
  }
  // CivetWeb read key and certificate at start: the private copy goes now (not at Stop, which a
  // crash would skip).
  if (!tls_pem_.empty()) ::unlink(tls_pem_.c_str());
  tls_pem_.clear();
  mg_set_request_handler(ctx_, "/", HandleRequest, api_.get());
  mg_server_port ports[4];
  const int n = mg_get_server_ports(ctx_, 4, ports);
  port_ = n > 0 ? ports[0].port : 0;
  host_ = addr.host;
}

void Server::Stop() {
  if (ctx_ == nullptr) return;
  mg_stop(ctx_);
  ctx_ = nullptr;
  port_ = 0;
  if (!tls_pem_.empty()) ::unlink(tls_pem_.c_str());
  tls_pem_.clear();
}

int ServeForever(const ServerOptions& options, std::atomic<bool>& stop, std::ostream& out) {
  try {
    Server server(options);
    server.Start();
    out << "serving " << server.url() << std::endl;
    while (!stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    server.Stop();
    return 0;
  } catch (const std::invalid_argument& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace clearrig::web
