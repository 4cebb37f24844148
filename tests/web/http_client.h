#pragma once
// A tiny blocking HTTP/1.1 client over a loopback TCP socket, for the web tests: one request per
// connection ("Connection: close"), read to EOF, parse status, headers and body.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <stdexcept>
#include <string>

namespace clearrig::web::testing {

/// A parsed response; status 0 when the server closed without answering.
struct HttpResponse {
  int status = 0;                             ///< HTTP status code
  std::map<std::string, std::string> headers; ///< header names lower-cased
  std::string body;                           ///< body bytes
  std::string raw;                            ///< everything received
  /// Header value or "".
  std::string Header(const std::string& name) const {
    const auto it = headers.find(name);
    return it == headers.end() ? std::string() : it->second;
  }
};

/// Sends `raw` bytes to 127.0.0.1:port and reads the reply until the server closes.
inline HttpResponse SendRaw(int port, const std::string& raw, int timeout_s = 20) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw std::runtime_error("socket failed");
  timeval tv{timeout_s, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof(tv));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    ::close(fd);
    throw std::runtime_error("connect to port " + std::to_string(port) + " failed");
  }
  std::size_t sent = 0;
  while (sent < raw.size()) {
    const ssize_t n = ::send(fd, raw.data() + sent, raw.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;  // the server may close early on an oversized request; read its answer
    sent += static_cast<std::size_t>(n);
  }
  HttpResponse r;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::recv(fd, buf, sizeof(buf), 0);
    if (n <= 0) break;
    r.raw.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  const std::size_t head_end = r.raw.find("\r\n\r\n");
  if (r.raw.compare(0, 9, "HTTP/1.1 ") != 0 && r.raw.compare(0, 9, "HTTP/1.0 ") != 0) return r;
  r.status = std::stoi(r.raw.substr(9, 3));
  const std::string head = r.raw.substr(0, head_end);
  std::size_t pos = head.find("\r\n");
  while (pos != std::string::npos && pos < head.size()) {
    const std::size_t next = head.find("\r\n", pos + 2);
    const std::string line = head.substr(pos + 2, (next == std::string::npos ? head.size() : next) - pos - 2);
    const std::size_t colon = line.find(':');
    if (colon != std::string::npos) {
      std::string name = line.substr(0, colon);
      std::transform(name.begin(), name.end(), name.begin(),
                     [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      std::string value = line.substr(colon + 1);
      value.erase(0, value.find_first_not_of(' '));
      r.headers[name] = value;
    }
    pos = next;
  }
  if (head_end != std::string::npos) r.body = r.raw.substr(head_end + 4);
  return r;
}

/// Sends one request with `method` for `target` (path + query, sent as given) and extra header
/// lines (each "Name: value\r\n").
inline HttpResponse Request(int port, const std::string& method, const std::string& target,
                            const std::string& extra_headers = "") {
  return SendRaw(port, method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n" + extra_headers +
                           "Connection: close\r\n\r\n");
}

/// GET `target`.
inline HttpResponse Get(int port, const std::string& target, const std::string& extra_headers = "") {
  return Request(port, "GET", target, extra_headers);
}

}  // namespace clearrig::web::testing
