#pragma once
// Inspecting the locators a participant, writer or reader really uses.

#include <string>
#include <vector>

#include <fastdds/rtps/common/Locator.h>

namespace clearrig::rig {

/// True when the locator is a shared-memory locator or a UDPv4/TCPv4 locator on 127.0.0.1.
bool IsLocalLocator(const eprosima::fastrtps::rtps::Locator_t& locator);
/// Human-readable form, e.g. "UDPv4:[127.0.0.1]:7411" or "SHM:[M]:7413".
std::string LocatorString(const eprosima::fastrtps::rtps::Locator_t& locator);

}  // namespace clearrig::rig
