#include "rig/lab_network.h"

#include <arpa/inet.h>

#include <cstdlib>
#include <memory>
#include <stdexcept>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

namespace clearrig::rig {

namespace {

namespace rtps = eprosima::fastrtps::rtps;

std::vector<std::string> Split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::size_t from = 0;
  while (from <= text.size()) {
    std::size_t to = text.find(sep, from);
    if (to == std::string::npos) to = text.size();
    out.push_back(text.substr(from, to - from));
    from = to + 1;
  }
  return out;
}

void CheckIpv4(const std::string& ip, const std::string& what) {
  in_addr a{};
  if (inet_pton(AF_INET, ip.c_str(), &a) != 1)
    throw std::invalid_argument(what + ": '" + ip + "' is not an IPv4 address");
}

std::string Env(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::string(v) : std::string();
}

rtps::Locator_t Udp(const std::string& ip, std::uint16_t port) {
  rtps::Locator_t l;
  l.kind = LOCATOR_KIND_UDPv4;
  rtps::IPLocator::setIPv4(l, ip);
  l.port = port;
  return l;
}

}  // namespace

std::vector<std::pair<std::string, std::uint16_t>> ParseServerList(const std::string& text,
                                                                   const std::string& what) {
  std::vector<std::pair<std::string, std::uint16_t>> out;
  for (const std::string& item : Split(text, ';')) {
    const std::size_t colon = item.rfind(':');
    if (colon == std::string::npos)
      throw std::invalid_argument(what + ": '" + item + "' is not IP:PORT");
    const std::string ip = item.substr(0, colon), port = item.substr(colon + 1);
    CheckIpv4(ip, what);
    char* end = nullptr;
    const long p = std::strtol(port.c_str(), &end, 10);
    if (port.empty() || *end != '\0' || p < 1 || p > 65535)
      throw std::invalid_argument(what + ": port '" + port + "' of '" + item +
                                  "' is not in 1..65535");
    out.emplace_back(ip, static_cast<std::uint16_t>(p));
  }
  return out;
}

std::vector<std::string> ParseAddressList(const std::string& text, const std::string& what) {
  std::vector<std::string> out;
  for (const std::string& ip : Split(text, ',')) {
    CheckIpv4(ip, what);
    out.push_back(ip);
  }
  return out;
}

LabNetwork LabNetworkFromEnvironment() {
  LabNetwork net;
  const std::string server = Env("CLEARRIG_DISCOVERY_SERVER");
  const std::string peers = Env("CLEARRIG_LAB_PEERS");
  const std::string iface = Env("CLEARRIG_LAB_INTERFACE");
  if (server.empty() && peers.empty()) return net;
  if (iface.empty())
    throw std::invalid_argument(std::string("CLEARRIG_LAB_INTERFACE: not set; the lab modes (") +
                                (server.empty() ? "CLEARRIG_LAB_PEERS" : "CLEARRIG_DISCOVERY_SERVER") +
                                ") bind UDP to this host's lab address, give it");
  CheckIpv4(iface, "CLEARRIG_LAB_INTERFACE");
  net.interface = iface;
  if (!server.empty()) {
    net.discovery = LabNetwork::Discovery::kServer;
    net.servers = ParseServerList(server, "CLEARRIG_DISCOVERY_SERVER");
  } else {
    net.discovery = LabNetwork::Discovery::kPeers;
    net.peers = ParseAddressList(peers, "CLEARRIG_LAB_PEERS");
  }
  return net;
}

void ExportLabNetwork(const std::string& discovery_server, const std::string& peers,
                      const std::string& interface) {
  if (!discovery_server.empty()) {
    (void)ParseServerList(discovery_server, "--discovery-server");
    setenv("CLEARRIG_DISCOVERY_SERVER", discovery_server.c_str(), 1);
  }
  if (!peers.empty()) {
    (void)ParseAddressList(peers, "--lab-peers");
    setenv("CLEARRIG_LAB_PEERS", peers.c_str(), 1);
  }
  if (!interface.empty()) {
    CheckIpv4(interface, "--lab-interface");
    setenv("CLEARRIG_LAB_INTERFACE", interface.c_str(), 1);
  }
}

void ApplyLabNetwork(const LabNetwork& net, eprosima::fastdds::dds::DomainParticipantQos& qos) {
  if (net.discovery == LabNetwork::Discovery::kLoopback) return;
  // UDP: the profile's UDPv4 transports are replaced by one bound to the lab address. The
  // shared-memory transport (if the profile has it) stays loaded, but the unicast locators below
  // are UDP only, so it is announced to no one: within a host too the lab modes talk UDP.
  auto& transports = qos.transport().user_transports;
  std::shared_ptr<eprosima::fastdds::rtps::UDPv4TransportDescriptor> proto;
  for (auto it = transports.begin(); it != transports.end();) {
    if (auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(*it)) {
      if (!proto) proto = udp;
      it = transports.erase(it);
    } else {
      ++it;
    }
  }
  auto udp = proto ? std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(*proto)
                   : std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  // Fast DDS sends to a participant of the same host on 127.0.0.1 (it rewrites local locators
  // to localhost), so the transport listens on loopback too; other hosts reach the lab address.
  udp->interfaceWhiteList = {net.interface, "127.0.0.1"};
  udp->maxInitialPeersRange = 32;
  transports.push_back(udp);
  qos.transport().use_builtin_transports = false;

  auto& builtin = qos.wire_protocol().builtin;
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(Udp(net.interface, 0));
  builtin.metatrafficMulticastLocatorList.clear();
  builtin.initialPeersList.clear();
  qos.wire_protocol().default_unicast_locator_list.clear();
  qos.wire_protocol().default_unicast_locator_list.push_back(Udp(net.interface, 0));
  qos.wire_protocol().default_multicast_locator_list.clear();
  auto& discovery = builtin.discovery_config;
  if (net.discovery == LabNetwork::Discovery::kPeers) {
    discovery.discoveryProtocol = rtps::DiscoveryProtocol_t::SIMPLE;
    for (const std::string& ip : net.peers) builtin.initialPeersList.push_back(Udp(ip, 0));
    builtin.initialPeersList.push_back(Udp(net.interface, 0));  // participants of this host
    return;
  }
  discovery.discoveryProtocol = net.observer ? rtps::DiscoveryProtocol_t::SUPER_CLIENT : rtps::DiscoveryProtocol_t::CLIENT;
  discovery.m_DiscoveryServers.clear();
  for (std::size_t id = 0; id < net.servers.size(); ++id) {
    rtps::RemoteServerAttributes server;
    rtps::GuidPrefix_t prefix;
    if (!rtps::get_server_client_default_guidPrefix(static_cast<int>(id), prefix))
      throw std::invalid_argument("CLEARRIG_DISCOVERY_SERVER: server id " + std::to_string(id) +
                                  " has no default GUID prefix");
    server.guidPrefix = prefix;
    server.metatrafficUnicastLocatorList.push_back(Udp(net.servers[id].first, net.servers[id].second));
    discovery.m_DiscoveryServers.push_back(server);
  }
}

std::string DescribeLabNetwork(const LabNetwork& net, const std::string& profile) {
  switch (net.discovery) {
    case LabNetwork::Discovery::kLoopback:
      return "discovery loopback (profile " + profile + ")";
    case LabNetwork::Discovery::kPeers: {
      std::string peers;
      for (const auto& p : net.peers) peers += (peers.empty() ? "" : ",") + p;
      return "discovery static peers " + peers + ", interface " + net.interface +
             " (profile " + profile + " QoS; UDPv4 only, no multicast)";
    }
    case LabNetwork::Discovery::kServer: {
      std::string servers;
      for (std::size_t i = 0; i < net.servers.size(); ++i)
        servers += (i ? ";" : "") + net.servers[i].first + ":" +
                   std::to_string(net.servers[i].second) + " (id " + std::to_string(i) + ")";
      return std::string(net.observer ? "discovery server (super client) " : "discovery server ") + servers + ", interface " + net.interface + " (profile " +
             profile + " QoS; UDPv4 only, no multicast)";
    }
  }
  return "";
}

}  // namespace clearrig::rig
