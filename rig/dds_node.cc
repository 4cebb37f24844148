#include "rig/dds_node.h"

#include "rig/dds_security.h"

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

namespace clearrig::rig {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {
// CLEARRIG_DDS_LOG=warning|info raises Fast DDS's log level (default: errors only) for the
// processes that inherit it: middleware warnings (shared-memory ports, unmatching) in node logs.
void ApplyDdsLogLevel() {
  // Fast DDS's default consumer writes to stdout, where `clearance run --json` writes its
  // document (and a node's stdout is its driver's): a middleware error once landed inside the
  // JSON a test parsed. Every Fast DDS message goes to stderr, once per process.
  static const bool to_stderr = [] {
    dds::Log::ClearConsumers();
    auto consumer = std::make_unique<dds::StdoutErrConsumer>();
    consumer->stderr_threshold(dds::Log::Kind::Info);
    dds::Log::RegisterConsumer(std::move(consumer));
    return true;
  }();
  (void)to_stderr;
  const char* level = std::getenv("CLEARRIG_DDS_LOG");
  if (level == nullptr) return;
  const std::string l(level);
  if (l == "warning") dds::Log::SetVerbosity(dds::Log::Warning);
  if (l == "info") dds::Log::SetVerbosity(dds::Log::Info);
}
}  // namespace

std::unique_lock<std::mutex> LockDdsProfiles() {
  static std::mutex mutex;
  return std::unique_lock<std::mutex>(mutex);
}

DdsNode::DdsNode(const DdsNodeOptions& options)
    : profile_path_(ResolveDdsProfilePath(options.profile_path)), shared_memory_(options.shared_memory) {
  ApplyDdsLogLevel();
  auto* factory = dds::DomainParticipantFactory::get_instance();
  auto profiles = LockDdsProfiles();
  // The profile may already be loaded (FASTRTPS_DEFAULT_PROFILES_FILE or an earlier node);
  // loading the same profiles twice only logs errors, so load only when it is missing.
  factory->load_profiles();  // FASTRTPS_DEFAULT_PROFILES_FILE first, so it is not loaded after ours
  dds::DomainParticipantQos qos;
  ReturnCode_t loaded = ReturnCode_t::RETCODE_OK;
  if (factory->get_participant_qos_from_profile(options.participant_profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    loaded = factory->load_XML_profiles_file(profile_path_);
  }
  if (factory->get_participant_qos_from_profile(options.participant_profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("DDS profile '" + options.participant_profile + "' not found in '" +
                             profile_path_ + "'" +
                             (loaded == ReturnCode_t::RETCODE_OK ? "" : " (file failed to load)"));
  }
  profiles.unlock();
  qos.name(options.name);
  if (!shared_memory_) {
    auto& transports = qos.transport().user_transports;
    transports.erase(std::remove_if(transports.begin(), transports.end(),
                                    [](const auto& t) {
                                      return std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(t) != nullptr;
                                    }),
                     transports.end());
    if (transports.empty()) {
      throw std::runtime_error("DDS profile '" + options.participant_profile + "' has no transport besides shared memory");
    }
  }
  const LabNetwork net = options.network ? *options.network : LabNetworkFromEnvironment();
  ApplyLabNetwork(net, qos);
  network_description_ = DescribeLabNetwork(net, options.participant_profile) + ", file " + profile_path_;
  if (options.lease.count() > 0) {
    auto& discovery = qos.wire_protocol().builtin.discovery_config;
    discovery.leaseDuration = DdsDuration(options.lease);
    discovery.leaseDuration_announcementperiod = DdsDuration(options.lease / 4);
  }
  // Announced to every other participant (SPDP property list), so that a peer listing
  // (`clearance self-check --peers`) names each node's host and process.
  char host[256] = {};
  if (::gethostname(host, sizeof(host) - 1) != 0) host[0] = '\0';
  qos.properties().properties().emplace_back("clearrig.host", host, true);
  qos.properties().properties().emplace_back("clearrig.pid", std::to_string(::getpid()), true);
  const std::string security_dir = options.security_dir ? *options.security_dir : SecurityDirFromEnvironment();
  if (!security_dir.empty()) {
    ApplySecurity(security_dir, options.security_role, options.name, qos);  // throws naming a missing file
    secure_ = true;
    network_description_ += ", DDS-Security role " + options.security_role + " (" + security_dir + ")";
  }
  participant_ = factory->create_participant(static_cast<dds::DomainId_t>(options.domain), qos, options.listener,
                                             dds::StatusMask::none());
  if (participant_ == nullptr) {
    throw std::runtime_error("cannot create DDS participant from profile '" + options.participant_profile +
                             "' on domain " + std::to_string(options.domain) +
                             (secure_ ? " with DDS-Security role " + options.security_role + " from " + security_dir +
                                            " (an expired or foreign certificate, or permissions not signed by its CA: "
                                            "see the security log lines above)"
                                      : std::string()));
  }
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    throw std::runtime_error("cannot create DDS publisher/subscriber");
  }
}

DdsNode::~DdsNode() {
  if (participant_ != nullptr) {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

dds::Topic* DdsNode::GetTopic(const std::string& topic, dds::TypeSupport type) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = topics_.find(topic);
  if (it != topics_.end()) return it->second;
  type.register_type(participant_);  // idempotent for the same type name
  dds::Topic* t = participant_->create_topic(topic, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw std::runtime_error("cannot create DDS topic '" + topic + "'");
  topics_[topic] = t;
  return t;
}

dds::DataWriter* DdsNode::CreateWriter(dds::Topic* topic, const std::string& qos_profile, MatchedParticipants* matched) {
  dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
  auto profiles = LockDdsProfiles();
  if (publisher_->get_datawriter_qos_from_profile(topic->get_name(), qos) != ReturnCode_t::RETCODE_OK &&
      publisher_->get_datawriter_qos_from_profile(qos_profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("no data_writer profile '" + qos_profile + "' in " + profile_path_);
  }
  profiles.unlock();
  if (!shared_memory_) qos.data_sharing().off();
  dds::DataWriter* w = matched ? publisher_->create_datawriter(topic, qos, matched, dds::StatusMask::publication_matched())
                               : publisher_->create_datawriter(topic, qos);
  if (w == nullptr) throw std::runtime_error("cannot create writer on '" + topic->get_name() + "'");
  return w;
}

dds::DataReader* DdsNode::CreateReader(dds::Topic* topic, const std::string& qos_profile,
                                       const std::function<void(dds::DataReaderQos&)>& tweak, MatchedParticipants* matched) {
  dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
  auto profiles = LockDdsProfiles();
  if (subscriber_->get_datareader_qos_from_profile(topic->get_name(), qos) != ReturnCode_t::RETCODE_OK &&
      subscriber_->get_datareader_qos_from_profile(qos_profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("no data_reader profile '" + qos_profile + "' in " + profile_path_);
  }
  profiles.unlock();
  if (tweak) tweak(qos);
  if (!shared_memory_) qos.data_sharing().off();
  dds::DataReader* r = matched ? subscriber_->create_datareader(topic, qos, matched, dds::StatusMask::subscription_matched())
                               : subscriber_->create_datareader(topic, qos);
  if (r == nullptr) throw std::runtime_error("cannot create reader on '" + topic->get_name() + "'");
  return r;
}

}  // namespace clearrig::rig
