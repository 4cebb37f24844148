#include "rig/dds_locators.h"

#include <sstream>

namespace clearrig::rig {

using eprosima::fastrtps::rtps::Locator_t;

bool IsLocalLocator(const Locator_t& l) {
  if (l.kind == LOCATOR_KIND_SHM) return true;
  if (l.kind == LOCATOR_KIND_UDPv4 || l.kind == LOCATOR_KIND_TCPv4) {
    // IPv4 addresses sit in the last four bytes of the 16-byte address.
    return l.address[12] == 127 && l.address[13] == 0 && l.address[14] == 0 && l.address[15] == 1;
  }
  return false;
}

std::string LocatorString(const Locator_t& l) {
  std::ostringstream os;
  os << l;
  return os.str();
}

}  // namespace clearrig::rig
