#pragma once
// Locating the project's DDS XML profile (deploy/dds/profiles.xml).

#include <string>

namespace clearrig::rig {

/// Name of the default, loopback-only participant profile.
inline constexpr const char* kLoopbackProfile = "clearrig_loopback";
/// Name of the documented lab-network profile (never used by tests).
inline constexpr const char* kLabProfile = "clearrig_lab";

/// Path of the DDS profile file to load, first found of: `flag` (when not empty), the
/// environment variable CLEARRIG_DDS_PROFILE, the path compiled in (CLEARRIG_DDS_PROFILE cmake
/// variable) when that file exists, else the profile embedded in the binary written once per
/// process to a temporary file. Throws std::runtime_error when `flag` or the environment names
/// a file that does not exist, or when the temporary file cannot be written.
std::string ResolveDdsProfilePath(const std::string& flag = "");

/// The profile XML embedded in the binary at build time (a copy of deploy/dds/profiles.xml).
const char* EmbeddedDdsProfile();

}  // namespace clearrig::rig
