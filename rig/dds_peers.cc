#include "rig/dds_peers.h"

#include <algorithm>
#include <cstdio>
#include <mutex>
#include <sstream>
#include <thread>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include "clearance/util/json_writer.h"
#include "rig/dds_locators.h"

namespace clearrig::rig {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

bool IsRigTopic(const std::string& topic) { return topic.rfind("clearrig/", 0) == 0; }

std::string Hex(const rtps::GuidPrefix_t& p) {
  std::string s;
  char b[4];
  for (unsigned i = 0; i < rtps::GuidPrefix_t::size; ++i) {
    std::snprintf(b, sizeof(b), i == 0 ? "%02x" : ".%02x", p.value[i]);
    s += b;
  }
  return s;
}

double Seconds(const eprosima::fastrtps::Duration_t& d) {
  if (d == eprosima::fastrtps::c_TimeInfinite) return -1.0;  // infinite
  return static_cast<double>(d.seconds) + static_cast<double>(d.nanosec) * 1e-9;
}
bool Longer(const eprosima::fastrtps::Duration_t& a, const eprosima::fastrtps::Duration_t& b) { return b < a; }
std::string Period(const eprosima::fastrtps::Duration_t& d) {
  const double s = Seconds(d);
  if (s < 0) return "infinite";
  std::ostringstream os;
  os << s << " s";
  return os.str();
}

const char* Reliability(dds::ReliabilityQosPolicyKind k) {
  return k == dds::RELIABLE_RELIABILITY_QOS ? "reliable" : "best effort";
}
const char* Durability(dds::DurabilityQosPolicyKind k) {
  switch (k) {
    case dds::VOLATILE_DURABILITY_QOS: return "volatile";
    case dds::TRANSIENT_LOCAL_DURABILITY_QOS: return "transient local";
    case dds::TRANSIENT_DURABILITY_QOS: return "transient";
    default: return "persistent";
  }
}
const char* Liveliness(dds::LivelinessQosPolicyKind k) {
  switch (k) {
    case dds::AUTOMATIC_LIVELINESS_QOS: return "automatic";
    case dds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS: return "manual by participant";
    default: return "manual by topic";
  }
}

/// The requested-vs-offered rules of the DDS specification (1.4, sec. 2.2.3): what keeps a
/// writer offering `w` from matching a reader requesting `r`.
std::vector<std::string> Incompatible(const dds::ReliabilityQosPolicy& wr, const dds::ReliabilityQosPolicy& rr,
                                      const dds::DurabilityQosPolicy& wd, const dds::DurabilityQosPolicy& rd,
                                      const dds::DeadlineQosPolicy& wdl, const dds::DeadlineQosPolicy& rdl,
                                      const dds::LivelinessQosPolicy& wl, const dds::LivelinessQosPolicy& rl,
                                      const dds::OwnershipQosPolicy& wo, const dds::OwnershipQosPolicy& ro) {
  std::vector<std::string> p;
  if (wr.kind == dds::BEST_EFFORT_RELIABILITY_QOS && rr.kind == dds::RELIABLE_RELIABILITY_QOS)
    p.push_back(std::string("reliability: writer ") + Reliability(wr.kind) + ", reader " + Reliability(rr.kind));
  if (wd.kind < rd.kind)
    p.push_back(std::string("durability: writer ") + Durability(wd.kind) + ", reader " + Durability(rd.kind));
  if (Longer(wdl.period, rdl.period))
    p.push_back("deadline: writer offers " + Period(wdl.period) + ", reader requests " + Period(rdl.period));
  if (wl.kind < rl.kind)
    p.push_back(std::string("liveliness: writer ") + Liveliness(wl.kind) + ", reader " + Liveliness(rl.kind));
  if (Longer(wl.lease_duration, rl.lease_duration))
    p.push_back("liveliness lease: writer " + Period(wl.lease_duration) + ", reader " + Period(rl.lease_duration));
  if (wo.kind != ro.kind) p.push_back("ownership kinds differ");
  return p;
}

/// The registered type name of each rig topic (topics.h), for the type check.
std::string TypeOf(const std::string& topic) {
  static const std::vector<std::pair<std::string, std::string>> types = [] {
    std::vector<std::pair<std::string, std::string>> t;
    const auto add = [&t](auto tag) {
      using T = decltype(tag);
      typename TopicTraits<T>::PubSubType ps;
      t.emplace_back(TopicTraits<T>::kTopic, ps.getName());
    };
    add(idl::PlantConfig{});
    add(idl::RunControl{});
    add(idl::SensorFrame{});
    add(idl::ActuatorFrame{});
    add(idl::PilotCommand{});
    add(idl::TraceBlock{});
    add(idl::NodeStatus{});
    add(idl::CampaignProgress{});
    return t;
  }();
  for (const auto& [name, type] : types)
    if (name == topic) return type;
  return "";
}

class Listener : public dds::DomainParticipantListener {
 public:
  void on_participant_discovery(dds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status != rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT &&
        info.status != rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT)
      return;
    std::lock_guard<std::mutex> lock(mutex_);
    PeerParticipant& p = participants_[Get(info.info.m_guid.guidPrefix)];
    p.name = info.info.m_participantName.to_string();
    for (auto it = info.info.m_properties.begin(); it != info.info.m_properties.end(); ++it) {
      if (it->first() == "clearrig.host") p.host = it->second();
      if (it->first() == "clearrig.pid") p.pid = it->second();
    }
    p.locators.clear();
    for (const auto& l : info.info.metatraffic_locators.unicast) Add(p.locators, LocatorString(l) + " (discovery)");
    for (const auto& l : info.info.default_locators.unicast) Add(p.locators, LocatorString(l) + " (user)");
  }
  void on_subscriber_discovery(dds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override {
    if (info.status != rtps::ReaderDiscoveryInfo::DISCOVERED_READER) return;
    const auto& q = info.info.m_qos;
    Record(info.info.guid().guidPrefix, Raw{info.info.topicName().to_string(), info.info.typeName().to_string(), false,
                                            q.m_reliability, q.m_durability, q.m_deadline, q.m_liveliness, q.m_ownership});
  }
  void on_publisher_discovery(dds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    if (info.status != rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
    const auto& q = info.info.m_qos;
    Record(info.info.guid().guidPrefix, Raw{info.info.topicName().to_string(), info.info.typeName().to_string(), true,
                                            q.m_reliability, q.m_durability, q.m_deadline, q.m_liveliness, q.m_ownership});
  }

  /// The participants discovered so far, each endpoint judged against the profile's opposite
  /// side of its topic (the QoS profiles of `pub` / `sub`).
  std::vector<PeerParticipant> Judge(dds::Publisher* pub, dds::Subscriber* sub) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto profiles = LockDdsProfiles();
    std::vector<PeerParticipant> out = participants_;
    for (std::size_t i = 0; i < out.size(); ++i) {
      for (const Raw& e : raw_[i]) {
        PeerEndpoint pe{e.topic, e.type, e.writer, {}, Seconds(e.deadline.period), Liveliness(e.liveliness.kind),
                        Seconds(e.liveliness.lease_duration)};
        if (e.writer) {
          dds::DataReaderQos ours;  // the profile's reader on that topic, which this writer must match
          if (sub->get_datareader_qos_from_profile(e.topic, ours) != ReturnCode_t::RETCODE_OK) {
            pe.problems.push_back("topic not in this profile");
          } else {
            pe.problems = Incompatible(e.reliability, ours.reliability(), e.durability, ours.durability(), e.deadline,
                                       ours.deadline(), e.liveliness, ours.liveliness(), e.ownership, ours.ownership());
          }
        } else {
          dds::DataWriterQos ours;  // the profile's writer on that topic, which this reader must match
          if (pub->get_datawriter_qos_from_profile(e.topic, ours) != ReturnCode_t::RETCODE_OK) {
            pe.problems.push_back("topic not in this profile");
          } else {
            pe.problems = Incompatible(ours.reliability(), e.reliability, ours.durability(), e.durability, ours.deadline(),
                                       e.deadline, ours.liveliness(), e.liveliness, ours.ownership(), e.ownership);
          }
        }
        const std::string expected = TypeOf(e.topic);
        if (!expected.empty() && e.type != expected)
          pe.problems.push_back("type '" + e.type + "', this profile's is '" + expected + "'");
        out[i].endpoints.push_back(std::move(pe));
      }
    }
    return out;
  }

 private:
  struct Raw {  // an endpoint as announced
    std::string topic, type;
    bool writer;
    dds::ReliabilityQosPolicy reliability;
    dds::DurabilityQosPolicy durability;
    dds::DeadlineQosPolicy deadline;
    dds::LivelinessQosPolicy liveliness;
    dds::OwnershipQosPolicy ownership;
  };
  static void Add(std::vector<std::string>& v, const std::string& s) {
    if (std::find(v.begin(), v.end(), s) == v.end()) v.push_back(s);
  }
  std::size_t Get(const rtps::GuidPrefix_t& prefix) {  // index of the participant, added when new
    const std::string hex = Hex(prefix);
    for (std::size_t i = 0; i < participants_.size(); ++i)
      if (participants_[i].guid_prefix == hex) return i;
    participants_.push_back(PeerParticipant{});
    participants_.back().guid_prefix = hex;
    raw_.emplace_back();
    return participants_.size() - 1;
  }
  void Record(const rtps::GuidPrefix_t& prefix, Raw e) {
    if (!IsRigTopic(e.topic)) return;
    std::lock_guard<std::mutex> lock(mutex_);
    auto& eps = raw_[Get(prefix)];
    for (auto& x : eps) {
      if (x.topic == e.topic && x.writer == e.writer) {
        x = std::move(e);
        return;
      }
    }
    eps.push_back(std::move(e));
  }

  std::mutex mutex_;
  std::vector<PeerParticipant> participants_;  // endpoints filled by Judge
  std::vector<std::vector<Raw>> raw_;          // per participant, as announced
};

}  // namespace

std::string PeerParticipant::Role() const {
  const auto writes = [this](const char* topic) {
    return std::any_of(endpoints.begin(), endpoints.end(), [topic](const PeerEndpoint& e) { return e.writer && e.topic == topic; });
  };
  if (writes(kTopicSensors)) return "plant";
  if (writes(kTopicActuators)) return "scas";
  if (writes(kTopicConfig)) return "driver";
  return "other";
}

int PeerReport::Mismatches() const {
  int n = 0;
  for (const auto& p : participants)
    for (const auto& e : p.endpoints) n += e.problems.empty() ? 0 : 1;
  return n;
}

bool PeerReport::Has(const std::string& role) const {
  return std::any_of(participants.begin(), participants.end(), [&role](const PeerParticipant& p) { return p.Role() == role; });
}

PeerReport DiscoverPeers(const DdsNodeOptions& options, std::chrono::milliseconds listen) {
  Listener listener;
  DdsNodeOptions o = options;
  o.listener = &listener;
  if (o.security_role.empty()) o.security_role = "monitor";
  // A discovery server tells a plain client only of the participants it shares topics with,
  // and this one has none: listen as a super client, which hears of every participant.
  LabNetwork net = options.network ? *options.network : LabNetworkFromEnvironment();
  net.observer = true;
  o.network = net;
  DdsNode node(o);
  const auto t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(listen);
  PeerReport r;
  r.network = node.network_description();
  r.listened_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.participants = listener.Judge(node.publisher(), node.subscriber());
  return r;
}

void PrintPeerReport(const PeerReport& r, std::ostream& out) {
  out << "dds peers: " << r.network << "; listened " << static_cast<int>(r.listened_s * 10 + 0.5) / 10.0 << " s, "
      << r.participants.size() << " participant(s)\n";
  for (const auto& p : r.participants) {
    out << "  " << p.Role() << "  '" << p.name << "'";
    if (!p.host.empty()) out << " on host " << p.host;
    if (!p.pid.empty()) out << ", pid " << p.pid;
    out << "  (guid " << p.guid_prefix << ")\n";
    for (const auto& l : p.locators) out << "      locator " << l << "\n";
    for (const auto& e : p.endpoints) {
      out << "      " << (e.writer ? "writes " : "reads  ") << e.topic << " (" << e.type << "): "
          << (e.problems.empty() ? "QoS and type match this profile" : "MISMATCH") << "\n";
      for (const auto& why : e.problems) out << "        - " << why << "\n";
    }
  }
  out << "dds peers: " << (r.Has("plant") ? "plant found" : "NO plant") << ", " << (r.Has("scas") ? "SCAS found" : "NO SCAS")
      << ", " << r.Mismatches() << " endpoint mismatch(es)\n";
}

std::string PeerReportJson(const PeerReport& r) {
  clearance::JsonWriter w;
  w.BeginObject().Key("network").String(r.network).Key("listened_s").Number(r.listened_s);
  w.Key("mismatches").Int(r.Mismatches()).Key("participants").BeginArray();
  for (const auto& p : r.participants) {
    w.BeginObject().Key("role").String(p.Role()).Key("name").String(p.name).Key("host").String(p.host);
    w.Key("pid").String(p.pid).Key("guid_prefix").String(p.guid_prefix).Key("locators").BeginArray();
    for (const auto& l : p.locators) w.String(l);
    w.EndArray().Key("endpoints").BeginArray();
    for (const auto& e : p.endpoints) {
      w.BeginObject().Key("topic").String(e.topic).Key("type").String(e.type).Key("kind").String(e.writer ? "writer" : "reader");
      w.Key("problems").BeginArray();
      for (const auto& why : e.problems) w.String(why);
      w.EndArray().EndObject();
    }
    w.EndArray().EndObject();
  }
  w.EndArray().EndObject();
  return w.str();
}

}  // namespace clearrig::rig
