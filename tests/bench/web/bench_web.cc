// HTTP throughput of the embedded server under wrk on loopback, bounded duration: the campaign
// list and a 10 000-box clearance map, against a static asset served by the same server in the
// same run (the reference). Prints a Markdown table for docs/benchmarks.md.
//
// Usage: bench_web [--duration S] [--threads T] [--connections C]   (defaults 5 s, 2, 16)

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <regex>
#include <string>
#include <vector>

#include "clearance/campaign/campaign_hash.h"
#include "clearance/results/records.h"
#include "db/sqlite_store.h"
#include "web/server.h"

namespace {

struct WrkResult {
  double requests_per_s = 0;
  double p99_ms = 0;
  double transfer_mb_s = 0;
  long non_2xx = 0;
};

double ToMs(double v, const std::string& unit) {
  if (unit == "us") return v / 1000.0;
  if (unit == "s") return v * 1000.0;
  return v;  // ms
}

WrkResult RunWrk(const std::string& url, int duration_s, int threads, int connections) {
  const std::string cmd = "timeout " + std::to_string(duration_s + 30) + " wrk --latency -t" +
                          std::to_string(threads) + " -c" + std::to_string(connections) + " -d" +
                          std::to_string(duration_s) + "s '" + url + "' 2>&1";
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("cannot run wrk");
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof(buf), p)) > 0) out.append(buf, n);
  ::pclose(p);
  WrkResult r;
  std::smatch m;
  if (std::regex_search(out, m, std::regex("Requests/sec:\\s+([0-9.]+)")))
    r.requests_per_s = std::stod(m[1]);
  if (std::regex_search(out, m, std::regex("99%\\s+([0-9.]+)(us|ms|s)")))
    r.p99_ms = ToMs(std::stod(m[1]), m[2]);
  if (std::regex_search(out, m, std::regex("Transfer/sec:\\s+([0-9.]+)(KB|MB|GB)")))
    r.transfer_mb_s = std::stod(m[1]) * (m[2] == "KB" ? 1e-3 : m[2] == "GB" ? 1e3 : 1.0);
  if (std::regex_search(out, m, std::regex("Non-2xx or 3xx responses:\\s+([0-9]+)")))
    r.non_2xx = std::stol(m[1]);
  if (r.requests_per_s == 0) std::cerr << out;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  int duration = 5, threads = 2, connections = 16;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    const int v = std::atoi(argv[i + 1]);
    if (v <= 0 || v > 64) { std::cerr << "bad value for " << a << "\n"; return 2; }
    if (a == "--duration") duration = std::min(v, 30);
    else if (a == "--threads") threads = v;
    else if (a == "--connections") connections = v;
    else { std::cerr << "unknown option " << a << "\n"; return 2; }
  }
  char tmpl[] = "/tmp/clearrig-bench-web-XXXXXX";
  if (!mkdtemp(tmpl)) return 1;
  const std::string dir = tmpl;
  const std::string path = dir + "/bench.db";

  // 20 campaigns; the newest has a polynomial stage whose map is 100 x 100 = 10 000 boxes.
  std::int64_t campaign = 0, stage = 0;
  {
    clearrig::db::SqliteStore store(path);
    for (int k = 0; k < 20; ++k) {
      clearance::CampaignRecord c;
      c.name = "bench_" + std::to_string(k);
      c.text = "name: bench_" + std::to_string(k) + "\n";
      c.text_hash = clearance::HashCampaignText(c.text);
      campaign = store.BeginCampaign(c);
      store.UpdateProgress(campaign, 10 * k, 200);
    }
    clearance::StageRecord s;
    s.campaign_id = campaign;
    s.name = "poly";
    s.method = clearance::MethodKind::kPolynomial;
    s.parameter_names = {"a", "b"};
    s.parameter_nominal = {0.5, 0.5};
    s.parameter_lo = {0.0, 0.0};
    s.parameter_hi = {1.0, 1.0};
    s.criterion_names = {"stab"};
    stage = store.BeginStage(s);
    std::vector<clearance::BoxRecord> boxes;
    for (int i = 0; i < 10000; ++i) {
      const double x = (i % 100) / 100.0, y = (i / 100) / 100.0;
      boxes.push_back({i, {x, y}, {x + 0.01, y + 0.01},
                       static_cast<clearance::BoxLabel>((i * 7) % 3), 0.5 - x - y, 1e-3, 7});
    }
    store.WriteBoxes(stage, boxes);
    store.FinishStage(stage, clearance::StageStatus::kCompleted, "{}", 10000);
  }

  clearrig::web::ServerOptions o;
  o.listen = "127.0.0.1:0";
  o.db_path = path;
  o.threads = 4;
  clearrig::web::Server server(o);
  server.Start();
  const std::string base = "http://127.0.0.1:" + std::to_string(server.port());
  struct Row {
    std::string name, target;
    WrkResult r;
  };
  std::vector<Row> rows = {
      {"static asset /style.css (reference)", "/style.css", {}},
      {"GET /api/v1/campaigns (20 campaigns)", "/api/v1/campaigns", {}},
      {"GET .../map?x=a&y=b (10 000 boxes)",
       "/api/v1/campaigns/" + std::to_string(campaign) + "/methods/" + std::to_string(stage) +
           "/map?x=a&y=b&limit=10000",
       {}},
  };
  for (auto& row : rows) row.r = RunWrk(base + row.target, duration, threads, connections);
  server.Stop();
  std::filesystem::remove_all(dir);

  const double ref = rows[0].r.requests_per_s;
  std::printf("| endpoint | req/s | p99 (ms) | MB/s | req/s vs static | non-2xx |\n");
  std::printf("|---|---:|---:|---:|---:|---:|\n");
  for (const auto& row : rows)
    std::printf("| %s | %.0f | %.2f | %.1f | %.4f | %ld |\n", row.name.c_str(),
                row.r.requests_per_s, row.r.p99_ms, row.r.transfer_mb_s,
                ref > 0 ? row.r.requests_per_s / ref : 0.0, row.r.non_2xx);
  bool ok = true;
  for (const auto& row : rows) ok = ok && row.r.requests_per_s > 0 && row.r.non_2xx == 0;
  return ok ? 0 : 1;
}
