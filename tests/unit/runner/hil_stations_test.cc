// The hil stage's queue over rig stations (clearance/runner/hil_stations.h): every point stored
// once whichever stations fly it, a rig fault retried on another station, a station that is down
// skipped until it is back, every station down for the timeout -> the rest stored as rig faults.
// The stations here are in-process fliers whose verdict is a function of the point (as a
// lockstep rig's is), so that which station flew a point cannot change its record.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "clearance/runner/hil_stations.h"

namespace clearance {
namespace {

using namespace std::chrono_literals;

// A station: pass when u(0) < 0.5, margin 0.5 - u(0); may fault on given points, or be down.
class TestStation final : public PointFlier {
 public:
  HilRunRecord Fly(const Eigen::VectorXd& u, const HilPlan&) override {
    ++flown;
    std::this_thread::sleep_for(fly_time);
    HilRunRecord r;
    const int point = static_cast<int>(u(1));
    {
      std::lock_guard<std::mutex> lock(mu);
      if (fault_points.count(point) > 0 || fault_all) {
        down = true;  // as a rig after a fault whose nodes are not back yet
        r.verdict = HilVerdict::kRigFault;
        r.fault = "rig fault: test fault at point " + std::to_string(point);
        return r;
      }
    }
    r.margin = 0.5 - u(0);
    r.verdict = r.margin > 0 ? HilVerdict::kPass : HilVerdict::kFail;
    if (throw_at == point) throw std::invalid_argument("point " + std::to_string(point) + " cannot be flown");
    return r;
  }
  bool WaitUp(std::chrono::milliseconds wait) override {
    {
      std::lock_guard<std::mutex> lock(mu);
      if (!down && !never_up) return true;
      if (down && back_after_fault) {
        down = false;
        return true;
      }
    }
    std::this_thread::sleep_for(std::min<std::chrono::milliseconds>(wait, 20ms));
    return false;
  }
  std::mutex mu;
  std::set<int> fault_points;
  bool fault_all = false;
  bool down = false;
  bool back_after_fault = true;
  bool never_up = false;
  int throw_at = -1;
  std::chrono::milliseconds fly_time{2};
  std::atomic<int> flown{0};
};

std::vector<std::pair<std::size_t, Eigen::VectorXd>> Points(int n) {
  std::vector<std::pair<std::size_t, Eigen::VectorXd>> p;
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd u(2);
    u << (i % 7) / 7.0, i;
    p.emplace_back(static_cast<std::size_t>(i), u);
  }
  return p;
}

struct Stored {
  std::map<std::size_t, HilRunRecord> runs;
  int calls = 0;
};

StationsOutcome Fly(std::vector<TestStation*> fliers, int n, Stored& out, std::chrono::milliseconds timeout = 5s) {
  std::vector<RigStation> st;
  for (std::size_t k = 0; k < fliers.size(); ++k) st.push_back(RigStation{"s" + std::to_string(k), fliers[k]});
  std::atomic<bool> stop{false};
  HilPlan plan;
  return FlyOnStations(st, Points(n), plan, timeout, stop, [&](std::size_t i, HilRunRecord& r) {
    ++out.calls;
    EXPECT_EQ(out.runs.count(i), 0u) << "point " << i << " stored twice";
    out.runs[i] = r;
  });
}

TEST(HilStations, three_stations_store_every_point_once_with_the_verdict_of_the_point) {
  // GIVEN three stations and 30 points
  TestStation a, b, c;
  Stored s;
  // WHEN the queue flies them
  const StationsOutcome o = Fly({&a, &b, &c}, 30, s);
  // THEN each point is stored once, with the verdict the point has (u0 < 0.5 passes)
  EXPECT_EQ(s.calls, 30);
  ASSERT_EQ(s.runs.size(), 30u);
  for (const auto& [i, r] : s.runs) {
    const double u0 = static_cast<double>(i % 7) / 7.0;
    EXPECT_EQ(r.verdict, u0 < 0.5 ? HilVerdict::kPass : HilVerdict::kFail) << i;
    EXPECT_DOUBLE_EQ(r.margin, 0.5 - u0) << i;
    EXPECT_TRUE(r.station == "s0" || r.station == "s1" || r.station == "s2") << r.station;
  }
  // and all three stations flew points (each flight sleeps, so none can take them all)
  ASSERT_EQ(o.stations.size(), 3u);
  std::int64_t total = 0;
  for (const auto& t : o.stations) {
    EXPECT_GT(t.points, 0) << t.name;
    total += t.points;
  }
  EXPECT_EQ(total, 30);
  EXPECT_TRUE(o.all_down.empty());
}

TEST(HilStations, a_rig_fault_is_flown_again_on_another_station_and_stored_once) {
  // GIVEN station s0 faulting at points 3 and 8 (its nodes come back after each)
  TestStation a, b;
  a.fault_points = {3, 8};
  b.fault_points = {};
  Stored s;
  const StationsOutcome o = Fly({&a, &b}, 12, s);
  // THEN every point is stored once; the points s0 faulted at were flown by s1 (if s0 flew
  // them at all), never stored as rig faults
  ASSERT_EQ(s.runs.size(), 12u);
  EXPECT_EQ(s.calls, 12);
  for (const auto& [i, r] : s.runs) EXPECT_NE(r.verdict, HilVerdict::kRigFault) << i << ": " << r.fault;
  for (int p : {3, 8}) EXPECT_EQ(s.runs[static_cast<std::size_t>(p)].station, "s1") << p;
  EXPECT_EQ(o.stations[0].points + o.stations[1].points, 12);
}

TEST(HilStations, one_station_retries_a_fault_once_then_stores_it) {
  // GIVEN the only station, faulting at point 2 every time
  TestStation a;
  a.fault_points = {2};
  Stored s;
  Fly({&a}, 4, s);
  // THEN point 2 is stored as the rig fault after two attempts; the others fly
  ASSERT_EQ(s.runs.size(), 4u);
  EXPECT_EQ(s.runs[2].verdict, HilVerdict::kRigFault);
  EXPECT_EQ(s.runs[2].station, "s0");
  EXPECT_EQ(a.flown.load(), 5);  // 4 points + one retry
}

TEST(HilStations, a_station_that_is_down_is_skipped_and_the_others_fly_everything) {
  // GIVEN s1 never up
  TestStation a, b;
  b.never_up = true;
  Stored s;
  const StationsOutcome o = Fly({&a, &b}, 10, s);
  // THEN s0 flies every point, s1 none
  ASSERT_EQ(s.runs.size(), 10u);
  EXPECT_EQ(o.stations[0].points, 10);
  EXPECT_EQ(o.stations[1].points, 0);
  EXPECT_EQ(b.flown.load(), 0);
}

TEST(HilStations, every_station_down_for_the_timeout_stores_the_rest_as_rig_faults_naming_them) {
  // GIVEN two stations that fault on every point and do not come back
  TestStation a, b;
  a.fault_all = b.fault_all = true;
  a.back_after_fault = b.back_after_fault = false;
  Stored s;
  const auto t0 = std::chrono::steady_clock::now();
  const StationsOutcome o = Fly({&a, &b}, 6, s, 300ms);
  const auto took = std::chrono::steady_clock::now() - t0;
  // THEN every point is stored once (none lost) and the outcome names both stations
  ASSERT_EQ(s.runs.size(), 6u);
  for (const auto& [i, r] : s.runs) EXPECT_EQ(r.verdict, HilVerdict::kRigFault) << i;
  EXPECT_NE(o.all_down.find("s0: rig fault: test fault"), std::string::npos) << o.all_down;
  EXPECT_NE(o.all_down.find("s1: rig fault: test fault"), std::string::npos) << o.all_down;
  EXPECT_NE(s.runs[5].fault.find("no rig station up for"), std::string::npos) << s.runs[5].fault;
  // after the timeout, not before (and not much later)
  EXPECT_GE(took, 300ms);
  EXPECT_LT(took, 5s);
}

TEST(HilStations, a_station_back_within_the_timeout_flies_the_rest) {
  // GIVEN one station that faults at point 0, is down 200 ms, then is back
  TestStation a;
  a.fault_points = {0};
  a.back_after_fault = false;
  std::thread heal([&] {
    std::this_thread::sleep_for(200ms);
    std::lock_guard<std::mutex> lock(a.mu);
    a.fault_points.clear();
    a.back_after_fault = true;
  });
  Stored s;
  const StationsOutcome o = Fly({&a}, 5, s, 3s);
  heal.join();
  // THEN nothing is stored as a rig fault: point 0's retry flew once the station was back
  ASSERT_EQ(s.runs.size(), 5u);
  for (const auto& [i, r] : s.runs) EXPECT_NE(r.verdict, HilVerdict::kRigFault) << i;
  EXPECT_TRUE(o.all_down.empty());
}

TEST(HilStations, an_error_of_a_flier_ends_the_queue_and_is_rethrown) {
  TestStation a, b;
  a.throw_at = b.throw_at = 4;
  Stored s;
  EXPECT_THROW(Fly({&a, &b}, 20, s), std::invalid_argument);
  EXPECT_EQ(s.runs.count(4), 0u);
}

}  // namespace
}  // namespace clearance
