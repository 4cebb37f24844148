#include "clearance/runner/hil_stations.h"

#include <condition_variable>
#include <deque>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>

#include "clearance/util/log.h"

namespace clearance {
namespace {

using Clock = std::chrono::steady_clock;

struct Item {
  std::size_t slot = 0;  // into `points`
  int attempts = 0;      // rig faults so far
  int avoid = -1;        // the station whose run faulted: the retry goes elsewhere when it can
};

class Queue {
 public:
  Queue(const std::vector<RigStation>& stations, const std::vector<std::pair<std::size_t, Eigen::VectorXd>>& points,
        const HilPlan& plan, const std::atomic<bool>& stop,
        const std::function<void(std::size_t, HilRunRecord&)>& store)
      : stations_(stations), points_(points), plan_(plan), stop_(stop), store_(store),
        up_(stations.size(), false), reason_(stations.size(), "its nodes have not come up"),
        tally_(stations.size()) {
    for (std::size_t i = 0; i < points.size(); ++i) queue_.push_back(Item{i, 0, -1});
    for (std::size_t k = 0; k < stations.size(); ++k) tally_[k].name = stations[k].name;
  }

  StationsOutcome Run(std::chrono::milliseconds down_timeout) {
    std::vector<std::thread> workers;
    for (std::size_t k = 0; k < stations_.size(); ++k) workers.emplace_back([this, k] { Work(k); });
    std::optional<Clock::time_point> all_down_since;
    bool said_waiting = false, said_down = false;
    {
      std::unique_lock<std::mutex> lock(mu_);
      while (!finish_ && !stop_.load()) {
        if (queue_.empty() && in_flight_ == 0) break;  // every point stored
        bool any_up = false;
        for (bool u : up_) any_up = any_up || u;
        if (any_up || in_flight_ > 0) {
          if (said_down && any_up) log::Info("hil: a rig station is up again");
          said_down = false;
          all_down_since.reset();
        } else if (!all_down_since) {
          all_down_since = Clock::now();
          if (ever_up_) {
            said_down = true;
            log::Warn("hil: every rig station is down (" + DownList() + "); waiting up to " +
                      std::to_string(down_timeout.count() / 1000) + " s for one");
          }
        } else if (!ever_up_ && !said_waiting && Clock::now() - *all_down_since > std::chrono::seconds(3)) {
          said_waiting = true;
          log::Warn("hil: no rig station up yet (" + DownList() + "); waiting up to " +
                    std::to_string(down_timeout.count() / 1000) + " s for one");
        } else if (Clock::now() - *all_down_since > down_timeout) {
          outcome_.all_down = "no rig station up for " + std::to_string(down_timeout.count() / 1000) + " s (" + DownList() + ")";
          finish_ = true;
          break;
        }
        cv_.wait_for(lock, std::chrono::milliseconds(100));
      }
      finish_ = true;
      cv_.notify_all();
    }
    for (auto& w : workers) w.join();
    if (error_) std::rethrow_exception(error_);
    if (!outcome_.all_down.empty() && !stop_.load()) {
      // Every point left is stored as a rig fault: the campaign says which points were not flown.
      for (const Item& it : queue_) {
        HilRunRecord r;
        r.verdict = HilVerdict::kRigFault;
        r.margin = std::numeric_limits<double>::quiet_NaN();
        r.fault = "rig fault: " + outcome_.all_down;
        store_(points_[it.slot].first, r);
      }
    }
    outcome_.stations = tally_;
    return outcome_;
  }

 private:
  // "a: <why>, b: <why>" for the stations that are down (caller holds mu_).
  std::string DownList() const {
    std::string s;
    for (std::size_t k = 0; k < stations_.size(); ++k) {
      if (up_[k]) continue;
      s += (s.empty() ? "" : "; ") + stations_[k].name + ": " + reason_[k];
    }
    return s;
  }

  // The next item station k may fly (caller holds mu_): the first whose last fault was on
  // another station, or any when no other station is up.
  bool Take(std::size_t k, Item& out) {
    bool other_up = false;
    for (std::size_t j = 0; j < up_.size(); ++j) other_up = other_up || (j != k && up_[j]);
    for (auto it = queue_.begin(); it != queue_.end(); ++it) {
      if (it->avoid == static_cast<int>(k) && other_up) continue;
      out = *it;
      queue_.erase(it);
      return true;
    }
    return false;
  }

  void Work(std::size_t k) {
    try {
      WorkLoop(k);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu_);
      if (!error_) error_ = std::current_exception();
      finish_ = true;
      cv_.notify_all();
    }
  }

  void WorkLoop(std::size_t k) {
    PointFlier& flier = *stations_[k].flier;
    bool was_down_after_up = false;  // down after having flown: its rejoining is news
    for (;;) {
      Item item;
      {
        std::unique_lock<std::mutex> lock(mu_);
        for (;;) {
          if (finish_ || stop_.load()) return;
          if (queue_.empty() && in_flight_ == 0) {
            finish_ = true;
            cv_.notify_all();
            return;
          }
          if (!up_[k]) break;
          if (Take(k, item)) {
            ++in_flight_;
            break;
          }
          cv_.wait_for(lock, std::chrono::milliseconds(100));
        }
        if (!up_[k]) {
          lock.unlock();
          const bool up = flier.WaitUp(std::chrono::milliseconds(1000));
          lock.lock();
          if (up && !finish_) {
            up_[k] = true;
            ever_up_ = true;
            if (was_down_after_up) log::Info("hil: rig station '" + stations_[k].name + "' is back and flies points again");
            was_down_after_up = false;
            cv_.notify_all();
          }
          continue;
        }
      }
      HilRunRecord r = flier.Fly(points_[item.slot].second, plan_);
      std::lock_guard<std::mutex> lock(mu_);
      --in_flight_;
      cv_.notify_all();
      if (stop_.load()) return;  // a run cut short by a stop is no rig fault: --resume flies the point
      r.station = stations_[k].name;
      if (r.verdict == HilVerdict::kRigFault) {
        ++tally_[k].rig_faults;
        up_[k] = false;
        reason_[k] = r.fault;
        was_down_after_up = true;
        ++item.attempts;
        item.avoid = static_cast<int>(k);
        if (item.attempts < 2) {
          log::Warn("hil: rig fault on station '" + stations_[k].name + "' (" + r.fault + "); the point is flown again" +
                    (stations_.size() > 1 ? ", on another station when one is up" : ""));
          queue_.push_front(item);
          continue;
        }
      }
      ++tally_[k].points;
      store_(points_[item.slot].first, r);
    }
  }

  const std::vector<RigStation>& stations_;
  const std::vector<std::pair<std::size_t, Eigen::VectorXd>>& points_;
  const HilPlan& plan_;
  const std::atomic<bool>& stop_;
  const std::function<void(std::size_t, HilRunRecord&)>& store_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Item> queue_;
  int in_flight_ = 0;
  bool finish_ = false;
  bool ever_up_ = false;
  std::vector<bool> up_;
  std::vector<std::string> reason_;
  std::vector<StationTally> tally_;
  StationsOutcome outcome_;
  std::exception_ptr error_;
};

}  // namespace

StationsOutcome FlyOnStations(const std::vector<RigStation>& stations,
                              const std::vector<std::pair<std::size_t, Eigen::VectorXd>>& points, const HilPlan& plan,
                              std::chrono::milliseconds down_timeout, const std::atomic<bool>& stop,
                              const std::function<void(std::size_t, HilRunRecord&)>& store) {
  if (stations.empty()) throw std::invalid_argument("FlyOnStations: no rig station");
  for (const auto& s : stations)
    if (s.flier == nullptr) throw std::invalid_argument("FlyOnStations: station '" + s.name + "' has no rig");
  if (points.empty()) {
    StationsOutcome out;
    for (const auto& s : stations) out.stations.push_back(StationTally{s.name});
    return out;
  }
  Queue q(stations, points, plan, stop, store);
  return q.Run(down_timeout);
}

}  // namespace clearance
