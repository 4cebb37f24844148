#pragma once
// The rig across a lab network (docs/lab.md): which discovery a participant uses and on which
// address, given on the command line or in the environment, never by editing the XML profile.
// The loaded participant profile keeps its QoS (leases, transports' buffers); the lab settings
// replace its UDP transport, locators and discovery:
//   loopback  the profile as loaded (clearrig_loopback: 127.0.0.1 only) - the default;
//   peers     static unicast discovery: UDPv4 bound to CLEARRIG_LAB_INTERFACE, initial peers
//             CLEARRIG_LAB_PEERS (the other hosts' addresses), no multicast;
//   server    Fast DDS Discovery Server client of CLEARRIG_DISCOVERY_SERVER (IP:PORT[;IP:PORT],
//             the `fastdds discovery -i N` servers in that order), UDPv4 bound to
//             CLEARRIG_LAB_INTERFACE, no multicast.
// The lab modes talk UDPv4 only: the participant announces only its UDP locators (the lab
// address), so participants of one host use UDP over 127.0.0.1 too (`self-check --peers`
// lists the locators; measured on the namespace lab, 2026-12-20). The profile's shared-memory
// transport stays loaded but carries nothing.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace eprosima::fastdds::dds {
class DomainParticipantQos;
}

namespace clearrig::rig {

/// The lab network settings of one participant.
struct LabNetwork {
  enum class Discovery { kLoopback, kPeers, kServer };
  Discovery discovery = Discovery::kLoopback;
  std::string interface;                                     ///< own IPv4 address (lab modes)
  std::vector<std::string> peers;                            ///< kPeers: other hosts' IPv4
  std::vector<std::pair<std::string, std::uint16_t>> servers;  ///< kServer: IP, port by id
  /// kServer: a Fast DDS SUPER_CLIENT, to which the servers forward every participant's and
  /// endpoint's discovery data, not only those it shares a topic with (`self-check --peers`).
  bool observer = false;
};

/// Parses "IP:PORT[;IP:PORT...]" (a server list, ids in order). Throws std::invalid_argument
/// naming `what` and the bad element.
std::vector<std::pair<std::string, std::uint16_t>> ParseServerList(const std::string& text,
                                                                   const std::string& what);
/// Parses "IP[,IP...]". Throws std::invalid_argument naming `what` and the bad element.
std::vector<std::string> ParseAddressList(const std::string& text, const std::string& what);

/// The settings from CLEARRIG_DISCOVERY_SERVER, CLEARRIG_LAB_PEERS and CLEARRIG_LAB_INTERFACE
/// (server wins over peers; both need the interface). Throws std::invalid_argument naming the
/// variable for a bad value or a missing interface.
LabNetwork LabNetworkFromEnvironment();

/// Sets the variables LabNetworkFromEnvironment reads from command-line values (empty: keep the
/// environment), so that child processes inherit them. Throws std::invalid_argument as above.
void ExportLabNetwork(const std::string& discovery_server, const std::string& peers,
                      const std::string& interface);

/// Applies `net` to a participant QoS loaded from a profile (nothing for kLoopback).
void ApplyLabNetwork(const LabNetwork& net, eprosima::fastdds::dds::DomainParticipantQos& qos);

/// One line for the logs: "discovery loopback (profile clearrig_loopback)",
/// "discovery server 10.77.77.1:11811 (id 0), interface 10.77.77.2 (profile ... QoS; UDPv4
/// only, no multicast)", ...
std::string DescribeLabNetwork(const LabNetwork& net, const std::string& profile);

}  // namespace clearrig::rig
