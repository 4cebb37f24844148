#pragma once
// Minimal levelled logging to stderr. Not for real-time code (it formats and locks).

#include <atomic>
#include <cstdio>
#include <mutex>
#include <sstream>
#include <string>

namespace clearance::log {

enum class Level { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3, kOff = 4 };

/// The process-wide threshold; messages below it are dropped. Default kInfo.
inline std::atomic<Level>& Threshold() {
  static std::atomic<Level> level{Level::kInfo};
  return level;
}

/// Parses "debug", "info", "warn", "error", "off"; throws std::invalid_argument otherwise.
Level ParseLevel(const std::string& name);

/// Writes "clearance: <level>: <message>" to stderr when level >= Threshold().
void Write(Level level, const std::string& message);

inline void Debug(const std::string& m) { Write(Level::kDebug, m); }
inline void Info(const std::string& m) { Write(Level::kInfo, m); }
inline void Warn(const std::string& m) { Write(Level::kWarn, m); }
inline void Error(const std::string& m) { Write(Level::kError, m); }

}  // namespace clearance::log
