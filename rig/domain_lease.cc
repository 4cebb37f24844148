#include "rig/domain_lease.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <unistd.h>

#include <stdexcept>

namespace clearrig::rig {

namespace {

// True when a UDP port on 127.0.0.1 can be bound (nobody listens on it).
bool PortFree(int port) {
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (s < 0) return true;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool ok = ::bind(s, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0;
  ::close(s);
  return ok;
}

}  // namespace

DomainLease DomainLease::Acquire(int first, int last) {
  if (first < 0 || last > 232 || first > last) throw std::invalid_argument("DomainLease: bad domain range");
  const int n = last - first + 1;
  const int start = static_cast<int>((static_cast<long long>(::getpid()) * 67) % n);  // spread sequential pids
  for (int i = 0; i < n; ++i) {
    const int d = first + (start + i) % n;
    const std::string path = "/tmp/clearrig-dds-domain-" + std::to_string(d) + ".lock";
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd);
      continue;
    }
    if (!PortFree(7410 + 250 * d)) {  // a participant outside ClearRig's leases is on it
      ::close(fd);
      continue;
    }
    DomainLease l;
    l.domain_ = d;
    l.fd_ = fd;
    return l;
  }
  throw std::runtime_error("no free DDS domain in [" + std::to_string(first) + ", " + std::to_string(last) + "]");
}

DomainLease::~DomainLease() {
  if (fd_ >= 0) ::close(fd_);
}

DomainLease::DomainLease(DomainLease&& o) noexcept : domain_(o.domain_), fd_(o.fd_) {
  o.domain_ = -1;
  o.fd_ = -1;
}

DomainLease& DomainLease::operator=(DomainLease&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    domain_ = o.domain_;
    fd_ = o.fd_;
    o.domain_ = -1;
    o.fd_ = -1;
  }
  return *this;
}

}  // namespace clearrig::rig
