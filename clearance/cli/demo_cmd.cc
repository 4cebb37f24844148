// `clearance demo`: the main job. Runs the demo campaign (every method and the rig) and serves it.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "clearance/cli/command.h"
#include "web/server.h"
#include "clearance/cli/run_support.h"
#include "clearance/util/log.h"

#ifndef CLEARRIG_SOURCE_DIR
#define CLEARRIG_SOURCE_DIR "."
#endif

namespace clearance::cli {

int ServeUntilSignal(const clearrig::web::ServerOptions& o);

void RegisterDemoCommand(CLI::App& app) {
  AddCommand(app, "demo", "Run the demo campaigns into a database, then serve them on http://127.0.0.1:8080",
             [](CLI::App* cmd) {
               auto a = std::make_shared<RunArgs>();
               a->db = "out/demo.db";
               auto no_serve = std::make_shared<bool>(false);
               auto dir = std::make_shared<std::string>(std::string(CLEARRIG_SOURCE_DIR) + "/deploy/campaigns");
               auto only = std::make_shared<std::vector<std::string>>();
               cmd->add_option("--campaigns", *dir, "Folder of the demo campaign files")->capture_default_str();
               cmd->add_option("--only", *only, "Run only these demo campaign names (file stems)");
               cmd->add_option("--listen", a->listen, "HOST:PORT to serve on")->capture_default_str();
               cmd->add_flag("--no-serve", *no_serve, "Stop after the campaigns");
               AddCommonRunOptions(cmd, a.get());
               return [a, no_serve, dir, only] {
                 // The demo is the list in demo.list (one campaign file per line), in order.
                 const std::string list = *dir + "/demo.list";
                 std::ifstream in(list);
                 if (!in) throw std::invalid_argument("demo: cannot read " + list);
                 std::filesystem::create_directories(std::filesystem::path(a->db).parent_path().empty() ? "." : std::filesystem::path(a->db).parent_path());
                 std::string line;
                 while (std::getline(in, line)) {
                   if (line.empty() || line[0] == '#') continue;
                   if (!only->empty() && std::find(only->begin(), only->end(), std::filesystem::path(line).stem().string()) == only->end()) continue;
                   RunArgs r = *a;
                   r.campaign = *dir + "/" + line;
                   log::Info("demo: running " + r.campaign);
                   const int rc = RunCampaignCommand(r);
                   if (rc != kExitOk) return rc;
                 }
                 // The report of every demo campaign beside the database (docs/report.md), and
                 // its PDF when Chromium is installed.
                 ReportArgs report;
                 report.db = a->db;
                 report.all = true;
                 const std::filesystem::path dir_out = std::filesystem::path(a->db).parent_path();
                 report.out = (dir_out / "demo-report.html").string();
                 if (std::filesystem::exists("/usr/bin/chromium")) report.pdf = (dir_out / "demo-report.pdf").string();
                 if (WriteReport(report) != kExitOk) log::Warn("demo: the report's PDF was not printed");
                 if (*no_serve) return kExitOk;
                 std::cout << "demo results in " << a->db << "; dashboard at http://" << a->listen << "/ (Ctrl-C to stop)" << std::endl;
                 clearrig::web::ServerOptions so;
                 so.db_path = a->db;
                 so.listen = a->listen;
                 return ServeUntilSignal(so);
               };
             });
}

}  // namespace clearance::cli
