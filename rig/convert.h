#pragma once
// The one conversion layer between the IDL types (idl_gen/) and the rig's own types
// (rig/rig_types.h). Non-finite values are rejected here, at the edge.

#include "idl_gen/clearrig.h"
#include "rig/rig_types.h"

namespace clearrig::rig {

/// IDL configuration for `config`. Throws std::invalid_argument (as ValidateRunConfig) when it
/// does not fit the IDL bounds or holds non-finite values. Setup code.
idl::PlantConfig ToIdl(const RunConfig& config);
/// Run configuration from IDL. Throws std::invalid_argument naming the field when a count is out
/// of bounds, a value is non-finite or the configuration is inconsistent. Setup code.
RunConfig FromIdl(const idl::PlantConfig& msg);

/// Real-time conversions: fill `out`; return false (out unspecified) when a count is out of
/// bounds or a carried value is non-finite. Never allocate, never throw.
bool FromIdl(const idl::SensorFrame& msg, SensorSample& out) noexcept;
bool FromIdl(const idl::ActuatorFrame& msg, ActuatorSample& out) noexcept;
bool FromIdl(const idl::PilotCommand& msg, PilotSample& out) noexcept;
bool FromIdl(const idl::RunControl& msg, ControlMsg& out) noexcept;
bool FromIdl(const idl::NodeStatus& msg, StatusSample& out) noexcept;
bool FromIdl(const idl::CampaignProgress& msg, ProgressSample& out) noexcept;
/// A trace block; false when its counts exceed the bounds (invalid frames are dropped and counted
/// in out.invalid_frames). Allocates (the driver side).
bool FromIdl(const idl::TraceBlock& msg, TraceChunk& out);
/// Fill `out` from a rig sample; return false when a value is non-finite or a count is out of
/// bounds (nothing should then be published). Never allocate, never throw.
bool ToIdl(const SensorSample& s, idl::SensorFrame& out) noexcept;
bool ToIdl(const ActuatorSample& s, idl::ActuatorFrame& out) noexcept;
bool ToIdl(const PilotSample& s, idl::PilotCommand& out) noexcept;
bool ToIdl(const ControlMsg& s, idl::RunControl& out) noexcept;
bool ToIdl(const StatusSample& s, idl::NodeStatus& out) noexcept;
bool ToIdl(const ProgressSample& s, idl::CampaignProgress& out) noexcept;

}  // namespace clearrig::rig
