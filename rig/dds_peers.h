#pragma once
// `clearance self-check --peers`: which rig nodes this host's participant discovers on the
// domain, on which hosts and locators, and whether every endpoint they announce on a
// clearrig/ topic matches the QoS and type of this project's profile (docs/lab.md).

#include <chrono>
#include <ostream>
#include <string>
#include <vector>

#include "rig/dds_node.h"

namespace clearrig::rig {

/// One endpoint a discovered participant announced on a clearrig/ topic.
struct PeerEndpoint {
  std::string topic;                  ///< e.g. "clearrig/sensors"
  std::string type;                   ///< registered type name as announced
  bool writer = false;                ///< true: a DataWriter, false: a DataReader
  std::vector<std::string> problems;  ///< why it cannot match this profile's opposite side; empty: it can
  double deadline_s = -1.0;           ///< offered (writer) / requested (reader) deadline, s; < 0: infinite
  std::string liveliness;             ///< "automatic", "manual by participant", "manual by topic"
  double lease_s = -1.0;              ///< liveliness lease, s; < 0: infinite
};

/// One discovered participant.
struct PeerParticipant {
  std::string guid_prefix;                ///< RTPS GUID prefix, hex
  std::string name;                       ///< participant name (e.g. "rig-plant")
  std::string host;                       ///< property clearrig.host ("" for a foreign participant)
  std::string pid;                        ///< property clearrig.pid
  std::vector<std::string> locators;      ///< unicast locators (metatraffic and user), "UDPv4 10.77.77.1:7412"
  std::vector<PeerEndpoint> endpoints;    ///< its endpoints on clearrig/ topics
  /// "plant" (writes sensors), "scas" (writes actuators), "driver" (writes config), or "other".
  std::string Role() const;
};

/// What a listening participant discovered.
struct PeerReport {
  std::string network;                        ///< this participant's profile and discovery (one line)
  double listened_s = 0.0;                    ///< how long it listened
  std::vector<PeerParticipant> participants;  ///< in order of discovery (not itself)
  /// Endpoints with QoS or type problems.
  int Mismatches() const;
  /// True when a participant of role `role` was discovered.
  bool Has(const std::string& role) const;
};

/// Creates a participant from the project's profile (lab settings from `options` or the
/// environment) that announces no endpoint, listens for `listen`, and returns what it
/// discovered. Throws std::runtime_error when the participant cannot be created.
PeerReport DiscoverPeers(const DdsNodeOptions& options, std::chrono::milliseconds listen);

/// The report as text (one block per participant) or as one JSON document.
void PrintPeerReport(const PeerReport& report, std::ostream& out);
std::string PeerReportJson(const PeerReport& report);

}  // namespace clearrig::rig
