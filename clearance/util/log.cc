#include "clearance/util/log.h"

#include <stdexcept>

namespace clearance::log {

Level ParseLevel(const std::string& name) {
  if (name == "debug") return Level::kDebug;
  if (name == "info") return Level::kInfo;
  if (name == "warn" || name == "warning") return Level::kWarn;
  if (name == "error") return Level::kError;
  if (name == "off") return Level::kOff;
  throw std::invalid_argument("--log-level: expected debug, info, warn, error or off, got '" + name + "'");
}

void Write(Level level, const std::string& message) {
  if (level < Threshold().load(std::memory_order_relaxed)) return;
  static std::mutex mutex;
  static const char* const kNames[] = {"debug", "info", "warn", "error", "off"};
  std::lock_guard<std::mutex> lock(mutex);
  std::fprintf(stderr, "clearance: %s: %s\n", kNames[static_cast<int>(level)], message.c_str());
}

}  // namespace clearance::log
