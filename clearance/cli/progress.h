#pragma once
// Terminal progress: a bar with rate and ETA on a TTY, plain periodic lines otherwise.

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>

#include <unistd.h>

namespace clearance::cli {

/// Thread-safe progress printer on stderr.
class ProgressPrinter {
 public:
  /// `quiet` disables all output.
  explicit ProgressPrinter(bool quiet) : quiet_(quiet), tty_(isatty(STDERR_FILENO) == 1) {}
  /// Reports `done` of `total` evaluations in `stage` (throttled: TTY 10 Hz, lines every 2 s).
  void Update(const std::string& stage, std::int64_t done, std::int64_t total) {
    if (quiet_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    if (stage != stage_) {
      Finish();
      stage_ = stage;
      start_ = now;
      last_ = now - std::chrono::hours(1);
    }
    const double since_last = std::chrono::duration<double>(now - last_).count();
    if (done < total && since_last < (tty_ ? 0.1 : 2.0)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
    const double eta = rate > 0 && total > done ? static_cast<double>(total - done) / rate : 0.0;
    const double frac = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 0.0;
    if (tty_) {
      const int width = 30;
      const int fill = static_cast<int>(frac * width);
      std::fprintf(stderr, "\r%-16.16s [%.*s%*s] %5.1f%% %9.0f/s ETA %6.1fs", stage.c_str(), fill,
                   "##############################", width - fill, "", 100.0 * frac, rate, eta);
      open_line_ = true;
    } else {
      std::fprintf(stderr, "clearance: progress: %s %lld/%lld (%.1f%%) %.0f/s ETA %.1fs\n", stage.c_str(),
                   static_cast<long long>(done), static_cast<long long>(total), 100.0 * frac, rate, eta);
    }
  }
  /// Ends the current bar line.
  void Finish() {
    if (open_line_) std::fputc('\n', stderr);
    open_line_ = false;
  }

 private:
  bool quiet_;
  bool tty_;
  bool open_line_ = false;
  std::mutex mutex_;
  std::string stage_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace clearance::cli
