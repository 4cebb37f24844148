#pragma once
// DDS topic names and the type each one carries. All topics live under "clearrig/".

#include <exception>

#include <fastcdr/exceptions/Exception.h>

#include "idl_gen/clearrigPubSubTypes.h"

namespace clearrig::rig {

inline constexpr const char* kTopicConfig = "clearrig/config";        ///< PlantConfig
inline constexpr const char* kTopicControl = "clearrig/control";      ///< RunControl
inline constexpr const char* kTopicSensors = "clearrig/sensors";      ///< SensorFrame
inline constexpr const char* kTopicActuators = "clearrig/actuators";  ///< ActuatorFrame
inline constexpr const char* kTopicPilot = "clearrig/pilot";          ///< PilotCommand
inline constexpr const char* kTopicTrace = "clearrig/trace";          ///< TraceBlock
inline constexpr const char* kTopicStatus = "clearrig/status";        ///< NodeStatus
inline constexpr const char* kTopicProgress = "clearrig/progress";    ///< CampaignProgress
/// Loopback self-check topic (carries PilotCommand); used only by DdsSelfCheck.
inline constexpr const char* kTopicSelfCheck = "clearrig/selfcheck";

/// The generated type support with every deserialisation error a refused sample. fastddsgen's
/// deserialize catches only NotEnoughMemoryException: a sample whose bytes are not CDR (a
/// hostile or broken writer on a rig topic; encapsulation kind neither CDR_BE nor CDR_LE) throws
/// BadParamException out of DataReader::take into the node. Refused (false), Fast DDS drops the
/// sample and the reader goes on (tests/dds/dds_hostile_test.cc).
template <class Generated>
class GuardedPubSubType final : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return Generated::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    } catch (const std::exception&) {
      return false;
    }
  }
};

/// Maps an IDL type to its (guarded) TopicDataType and its default topic (the QoS profile of
/// the topic is the data_writer/data_reader profile of the same name in profiles.xml).
template <class T>
struct TopicTraits;

#define CLEARRIG_TOPIC_TRAITS(Type, Topic)                        \
  template <>                                                     \
  struct TopicTraits<idl::Type> {                                 \
    using PubSubType = GuardedPubSubType<idl::Type##PubSubType>;  \
    static constexpr const char* kTopic = Topic;                  \
    static constexpr const char* kTypeName = #Type;               \
  };
CLEARRIG_TOPIC_TRAITS(PlantConfig, kTopicConfig)
CLEARRIG_TOPIC_TRAITS(RunControl, kTopicControl)
CLEARRIG_TOPIC_TRAITS(SensorFrame, kTopicSensors)
CLEARRIG_TOPIC_TRAITS(ActuatorFrame, kTopicActuators)
CLEARRIG_TOPIC_TRAITS(PilotCommand, kTopicPilot)
CLEARRIG_TOPIC_TRAITS(TraceBlock, kTopicTrace)
CLEARRIG_TOPIC_TRAITS(NodeStatus, kTopicStatus)
CLEARRIG_TOPIC_TRAITS(CampaignProgress, kTopicProgress)
#undef CLEARRIG_TOPIC_TRAITS

}  // namespace clearrig::rig
