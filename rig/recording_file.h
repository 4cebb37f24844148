#pragma once
// Recordings on disk: a versioned binary file holding the configuration as IDL bytes.

#include <string>

#include "rig/recording.h"

namespace clearrig::rig {

/// Writes the recording (binary, versioned; the configuration as IDL bytes). Throws
/// std::runtime_error when the file cannot be written.
void SaveRecording(const Recording& recording, const std::string& path);
/// Reads a recording written by SaveRecording. Throws std::runtime_error on a bad file.
Recording LoadRecording(const std::string& path);

}  // namespace clearrig::rig
