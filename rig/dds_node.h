#pragma once
// A DDS participant created from the project's profile, and typed writers/readers on the
// clearrig/ topics with QoS from the profile's per-topic data_writer/data_reader profiles.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/common/InstanceHandle.h>

#include "rig/dds_profile.h"
#include "rig/lab_network.h"
#include "rig/topics.h"

namespace clearrig::rig {

/// A period (deadline, lease) as a DDS duration (`period` <= 0: infinite).
inline eprosima::fastrtps::Duration_t DdsDuration(std::chrono::nanoseconds period) {
  if (period.count() <= 0) return eprosima::fastrtps::c_TimeInfinite;
  const auto ns = period.count();
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(ns / 1000000000), static_cast<uint32_t>(ns % 1000000000));
}

/// The participants of the remote endpoints matched to one writer or reader, kept from its
/// matched-status callbacks (Fast DDS 2.9 does not implement get_matched_subscriptions or
/// get_matched_publications). Give it to MakeWriter / MakeReader; it must outlive the endpoint.
class MatchedParticipants final : public eprosima::fastdds::dds::DataWriterListener,
                                  public eprosima::fastdds::dds::DataReaderListener {
 public:
  using Prefix = eprosima::fastrtps::rtps::GuidPrefix_t;
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& s) override {
    Update(s.last_subscription_handle, s.current_count_change);
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override {
    Update(s.last_publication_handle, s.current_count_change);
  }
  /// The participants with at least one endpoint matched now.
  std::set<Prefix> participants() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::set<Prefix> out;
    for (const auto& [p, n] : endpoints_) out.insert(p);
    return out;
  }
  /// Forgets every match (the endpoint was deleted: no callback says so).
  void Clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    endpoints_.clear();
  }

 private:
  void Update(const eprosima::fastrtps::rtps::InstanceHandle_t& h, int change) {
    const Prefix p = eprosima::fastrtps::rtps::iHandle2GUID(h).guidPrefix;
    std::lock_guard<std::mutex> lock(mutex_);
    if (change > 0) endpoints_[p] += change;
    if (change < 0 && (endpoints_[p] += change) <= 0) endpoints_.erase(p);
  }
  mutable std::mutex mutex_;
  std::map<Prefix, int> endpoints_;
};

/// Options of a DdsNode. Plain struct.
struct DdsNodeOptions {
  int domain = 0;                               ///< DDS domain id (one per rig)
  std::string profile_path;                     ///< profile file; empty: ResolveDdsProfilePath()
  std::string participant_profile = kLoopbackProfile;  ///< participant profile name
  std::string name = "clearrig";                ///< participant name (shown in discovery)
  /// false: no shared-memory transport and no data-sharing, whatever the profile says (the
  /// driver: a stall of its own must not cost it its ports, docs/icd.md "The driver's link").
  bool shared_memory = true;
  /// > 0: the participant lease announced to the others instead of the profile's (announced
  /// every lease / 4).
  std::chrono::milliseconds lease{0};
  /// Lab network settings (rig/lab_network.h); unset: from the environment
  /// (LabNetworkFromEnvironment, the loopback profile as loaded when nothing is set).
  std::optional<LabNetwork> network{};
  /// Optional listener given to the participant at creation (discovery callbacks from the
  /// first announcement on: `clearance self-check --peers`). Not owned; must outlive the node.
  eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr;
  /// DDS-Security (rig/dds_security.h): the role whose identity and permissions this
  /// participant uses (plant, scas, driver, selfcheck, monitor) ...
  std::string security_role{};
  /// ... from this directory; unset: CLEARRIG_SECURITY_DIR; empty: plain DDS.
  std::optional<std::string> security_dir{};
};

/// The lock around Fast DDS's XML profiles in this process. Fast DDS 2.9's XMLProfileManager
/// keeps them in static maps with no lock of its own: two participants made at once (the rig
/// stations start in parallel) loaded and read them concurrently, which once corrupted the heap
/// (a double free at exit, stations_campaign). Every load and every `get_*_qos_from_profile`
/// of the project holds it.
std::unique_lock<std::mutex> LockDdsProfiles();

template <class T>
class Writer;
template <class T>
class Reader;

/// One DDS participant with a publisher and a subscriber. Never created without the project's
/// profile. Not copyable or movable. Writers/readers it makes must be destroyed before it.
class DdsNode {
 public:
  /// Loads the profile file and creates the participant from the named profile.
  /// Throws std::runtime_error when the profile cannot be loaded or the participant not created.
  explicit DdsNode(const DdsNodeOptions& options);
  ~DdsNode();
  DdsNode(const DdsNode&) = delete;
  DdsNode& operator=(const DdsNode&) = delete;

  /// Writer on T's default topic (or `topic`), QoS from the profile named after the topic
  /// (falls back to the profile of T's default topic). Throws std::runtime_error on failure.
  /// `matched`: told of every reader matched and unmatched (not owned).
  template <class T>
  std::unique_ptr<Writer<T>> MakeWriter(const std::string& topic = TopicTraits<T>::kTopic,
                                        MatchedParticipants* matched = nullptr);
  /// Reader on T's default topic (or `topic`); see MakeWriter.
  template <class T>
  std::unique_ptr<Reader<T>> MakeReader(const std::string& topic = TopicTraits<T>::kTopic,
                                        MatchedParticipants* matched = nullptr);
  /// Reader on T's default topic with the topic profile's QoS changed by `tweak` (e.g. a
  /// requested deadline on a monitoring reader).
  template <class T>
  std::unique_ptr<Reader<T>> MakeReader(const std::function<void(eprosima::fastdds::dds::DataReaderQos&)>& tweak);

  /// The underlying participant (owned by this node).
  eprosima::fastdds::dds::DomainParticipant* participant() { return participant_; }
  /// The publisher and subscriber every writer and reader of this node belongs to (QoS profile
  /// lookups).
  eprosima::fastdds::dds::Publisher* publisher() { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() { return subscriber_; }
  /// The profile file that was loaded.
  const std::string& profile_path() const { return profile_path_; }
  /// True when the participant runs DDS-Security.
  bool secure() const { return secure_; }
  /// Which profile, discovery and interface this participant uses (one line, for the logs).
  const std::string& network_description() const { return network_description_; }

 private:
  eprosima::fastdds::dds::Topic* GetTopic(const std::string& topic,
                                          eprosima::fastdds::dds::TypeSupport type);
  eprosima::fastdds::dds::DataWriter* CreateWriter(eprosima::fastdds::dds::Topic* topic,
                                                   const std::string& qos_profile, MatchedParticipants* matched = nullptr);
  eprosima::fastdds::dds::DataReader* CreateReader(
      eprosima::fastdds::dds::Topic* topic, const std::string& qos_profile,
      const std::function<void(eprosima::fastdds::dds::DataReaderQos&)>& tweak = {},
      MatchedParticipants* matched = nullptr);

  std::string profile_path_;
  std::string network_description_;
  bool shared_memory_ = true;
  bool secure_ = false;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

/// Typed DataWriter. Not copyable. Write() is real-time safe in the sense of returning a
/// status (it may block up to the reliability max_blocking_time when the history is full).
template <class T>
class Writer {
 public:
  Writer(eprosima::fastdds::dds::Publisher* pub, eprosima::fastdds::dds::DataWriter* w)
      : pub_(pub), writer_(w) {}
  ~Writer() { pub_->delete_datawriter(writer_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Publishes one sample; returns false when the middleware refuses it.
  bool Write(const T& sample) { return writer_->write(const_cast<T*>(&sample)); }
  /// Asserts liveliness (MANUAL_BY_TOPIC writers); returns false on error.
  bool AssertLiveliness() {
    return writer_->assert_liveliness() == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }
  /// Sets the offered deadline period (`period` <= 0: infinite). Returns false when refused.
  bool SetDeadline(std::chrono::nanoseconds period) {
    auto q = writer_->get_qos();
    q.deadline().period = DdsDuration(period);
    return writer_->set_qos(q) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }
  /// Waits up to `timeout` until every matched reader acknowledged what was written (reliable
  /// writers); false on timeout. The last words of a node before it leaves (ICD M8).
  bool WaitAcknowledged(std::chrono::milliseconds timeout) {
    return writer_->wait_for_acknowledgments(DdsDuration(timeout)) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }
  /// Times a reader was not matched because of incompatible QoS (offered vs requested).
  int incompatible_qos() const {
    eprosima::fastdds::dds::OfferedIncompatibleQosStatus st;
    writer_->get_offered_incompatible_qos_status(st);
    return st.total_count;
  }
  /// Number of matched readers now.
  int matched() const {
    eprosima::fastdds::dds::PublicationMatchedStatus st;
    writer_->get_publication_matched_status(st);
    return st.current_count;
  }
  /// Waits until at least `n` readers are matched; returns false on timeout or once `*stop`.
  bool WaitForMatched(int n, std::chrono::milliseconds timeout, const std::atomic<bool>* stop = nullptr) {
    auto end = std::chrono::steady_clock::now() + timeout;
    while (matched() < n) {
      if (std::chrono::steady_clock::now() > end || (stop != nullptr && stop->load())) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return true;
  }
  /// The underlying DataWriter.
  eprosima::fastdds::dds::DataWriter* raw() { return writer_; }

 private:
  eprosima::fastdds::dds::Publisher* pub_;
  eprosima::fastdds::dds::DataWriter* writer_;
};

/// Typed DataReader. Not copyable.
template <class T>
class Reader {
 public:
  Reader(eprosima::fastdds::dds::Subscriber* sub, eprosima::fastdds::dds::DataReader* r)
      : sub_(sub), reader_(r) {}
  ~Reader() { sub_->delete_datareader(reader_); }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// Takes the next valid sample into `out`; returns false when none is available.
  bool Take(T& out) {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&out, &info) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) return true;
    }
    return false;
  }
  /// Blocks until an unread sample is available or `timeout` passes; returns true when one is.
  bool Wait(std::chrono::nanoseconds timeout) {
    const auto ns = timeout.count();
    eprosima::fastrtps::Duration_t d(static_cast<int32_t>(ns / 1000000000),
                                     static_cast<uint32_t>(ns % 1000000000));
    return reader_->wait_for_unread_message(d);
  }
  /// Times a writer was not matched because of incompatible QoS (offered vs requested).
  int incompatible_qos() const {
    eprosima::fastdds::dds::RequestedIncompatibleQosStatus st;
    reader_->get_requested_incompatible_qos_status(st);
    return st.total_count;
  }
  /// Number of matched writers now.
  int matched() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus st;
    reader_->get_subscription_matched_status(st);
    return st.current_count;
  }
  /// Waits until at least `n` writers are matched; returns false on timeout or once `*stop`.
  bool WaitForMatched(int n, std::chrono::milliseconds timeout, const std::atomic<bool>* stop = nullptr) {
    auto end = std::chrono::steady_clock::now() + timeout;
    while (matched() < n) {
      if (std::chrono::steady_clock::now() > end || (stop != nullptr && stop->load())) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return true;
  }
  /// Number of matched writers currently alive (liveliness QoS).
  int alive_writers() const {
    eprosima::fastdds::dds::LivelinessChangedStatus st;
    reader_->get_liveliness_changed_status(st);
    return st.alive_count;
  }
  /// Total requested-deadline misses so far.
  int deadline_misses() const {
    eprosima::fastdds::dds::RequestedDeadlineMissedStatus st;
    reader_->get_requested_deadline_missed_status(st);
    return st.total_count;
  }
  /// The underlying DataReader.
  eprosima::fastdds::dds::DataReader* raw() { return reader_; }

 private:
  eprosima::fastdds::dds::Subscriber* sub_;
  eprosima::fastdds::dds::DataReader* reader_;
};

template <class T>
std::unique_ptr<Writer<T>> DdsNode::MakeWriter(const std::string& topic, MatchedParticipants* matched) {
  using Traits = TopicTraits<T>;
  auto* t = GetTopic(topic, eprosima::fastdds::dds::TypeSupport(new typename Traits::PubSubType()));
  return std::make_unique<Writer<T>>(publisher_, CreateWriter(t, Traits::kTopic, matched));
}

template <class T>
std::unique_ptr<Reader<T>> DdsNode::MakeReader(const std::string& topic, MatchedParticipants* matched) {
  using Traits = TopicTraits<T>;
  auto* t = GetTopic(topic, eprosima::fastdds::dds::TypeSupport(new typename Traits::PubSubType()));
  return std::make_unique<Reader<T>>(subscriber_, CreateReader(t, Traits::kTopic, {}, matched));
}

template <class T>
std::unique_ptr<Reader<T>> DdsNode::MakeReader(
    const std::function<void(eprosima::fastdds::dds::DataReaderQos&)>& tweak) {
  using Traits = TopicTraits<T>;
  auto* t = GetTopic(Traits::kTopic, eprosima::fastdds::dds::TypeSupport(new typename Traits::PubSubType()));
  return std::make_unique<Reader<T>>(subscriber_, CreateReader(t, Traits::kTopic, tweak));
}

}  // namespace clearrig::rig
