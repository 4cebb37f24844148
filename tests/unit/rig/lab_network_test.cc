// Lab network settings (rig/lab_network.h): parsing with named errors, and what they do to a
// participant QoS. No participant is created.
#include <gtest/gtest.h>

#include <cstdlib>
#include <stdexcept>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include "rig/lab_network.h"

namespace clearrig::rig {
namespace {

namespace rtps = eprosima::fastrtps::rtps;

std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(LabNetwork, ParsesServerAndPeerListsAndNamesTheBadElement) {
  const auto s = ParseServerList("10.0.0.3:11811;10.0.0.4:11812", "x");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[1].first, "10.0.0.4");
  EXPECT_EQ(s[1].second, 11812);
  EXPECT_EQ(ParseAddressList("10.0.0.1,10.0.0.2", "y").size(), 2u);
  EXPECT_EQ(Message([] { ParseServerList("10.0.0.3", "S"); }), "S: '10.0.0.3' is not IP:PORT");
  EXPECT_EQ(Message([] { ParseServerList("10.0.0.3:0", "S"); }),
            "S: port '0' of '10.0.0.3:0' is not in 1..65535");
  EXPECT_EQ(Message([] { ParseAddressList("10.0.0.1,host", "P"); }),
            "P: 'host' is not an IPv4 address");
}

TEST(LabNetwork, EnvironmentNeedsTheInterfaceForALabMode) {
  unsetenv("CLEARRIG_DISCOVERY_SERVER");
  unsetenv("CLEARRIG_LAB_INTERFACE");
  setenv("CLEARRIG_LAB_PEERS", "10.0.0.2", 1);
  EXPECT_NE(Message([] { LabNetworkFromEnvironment(); }).find("CLEARRIG_LAB_INTERFACE: not set"),
            std::string::npos);
  setenv("CLEARRIG_LAB_INTERFACE", "10.0.0.1", 1);
  EXPECT_EQ(LabNetworkFromEnvironment().discovery, LabNetwork::Discovery::kPeers);
  setenv("CLEARRIG_DISCOVERY_SERVER", "10.0.0.3:11811", 1);  // the server wins
  EXPECT_EQ(LabNetworkFromEnvironment().discovery, LabNetwork::Discovery::kServer);
  unsetenv("CLEARRIG_DISCOVERY_SERVER");
  unsetenv("CLEARRIG_LAB_PEERS");
  unsetenv("CLEARRIG_LAB_INTERFACE");
  EXPECT_EQ(LabNetworkFromEnvironment().discovery, LabNetwork::Discovery::kLoopback);
}

TEST(LabNetwork, ServerModeMakesAClientOfServerZeroBoundToTheLabAddressAndLoopback) {
  eprosima::fastdds::dds::DomainParticipantQos qos;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = {"127.0.0.1"};
  qos.transport().user_transports.push_back(udp);
  LabNetwork net;
  net.discovery = LabNetwork::Discovery::kServer;
  net.interface = "10.0.0.2";
  net.servers = {{"10.0.0.3", 11811}};
  ApplyLabNetwork(net, qos);
  const auto& d = qos.wire_protocol().builtin.discovery_config;
  EXPECT_EQ(d.discoveryProtocol, rtps::DiscoveryProtocol_t::CLIENT);
  ASSERT_EQ(d.m_DiscoveryServers.size(), 1u);
  rtps::GuidPrefix_t zero;
  ASSERT_TRUE(rtps::get_server_client_default_guidPrefix(0, zero));
  EXPECT_EQ(d.m_DiscoveryServers.front().guidPrefix, zero);
  const auto& loc = *d.m_DiscoveryServers.front().metatrafficUnicastLocatorList.begin();
  EXPECT_EQ(rtps::IPLocator::ip_to_string(loc), "10.0.0.3");
  EXPECT_EQ(loc.port, 11811u);
  ASSERT_EQ(qos.transport().user_transports.size(), 1u);
  const auto lab = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(
      qos.transport().user_transports[0]);
  ASSERT_TRUE(lab);
  EXPECT_EQ(lab->interfaceWhiteList, (std::vector<std::string>{"10.0.0.2", "127.0.0.1"}));
  const auto& meta = qos.wire_protocol().builtin.metatrafficUnicastLocatorList;
  ASSERT_EQ(meta.size(), 1u);
  EXPECT_EQ(rtps::IPLocator::ip_to_string(*meta.begin()), "10.0.0.2");
  EXPECT_TRUE(qos.wire_protocol().builtin.metatrafficMulticastLocatorList.empty());
}

TEST(LabNetwork, PeersModeListsTheOtherHostsAsInitialPeers) {
  eprosima::fastdds::dds::DomainParticipantQos qos;
  LabNetwork net;
  net.discovery = LabNetwork::Discovery::kPeers;
  net.interface = "10.0.0.1";
  net.peers = {"10.0.0.2", "10.0.0.3"};
  ApplyLabNetwork(net, qos);
  EXPECT_EQ(qos.wire_protocol().builtin.discovery_config.discoveryProtocol,
            rtps::DiscoveryProtocol_t::SIMPLE);
  std::vector<std::string> peers;
  for (const auto& l : qos.wire_protocol().builtin.initialPeersList)
    peers.push_back(rtps::IPLocator::ip_to_string(l));
  EXPECT_EQ(peers, (std::vector<std::string>{"10.0.0.2", "10.0.0.3", "10.0.0.1"}));
}

}  // namespace
}  // namespace clearrig::rig
