// `clearance serve`: the read-only JSON API and dashboard over a result database.
#include <atomic>
#include <csignal>
#include <iostream>

#include "clearance/cli/command.h"
#include "web/server.h"

namespace clearance::cli {
namespace {
std::atomic<bool> g_serve_stop{false};
extern "C" void OnServeSignal(int) { g_serve_stop.store(true); }
}  // namespace

/// Serves `db` on `listen` until SIGINT/SIGTERM; returns the exit code.
int ServeUntilSignal(const std::string& db, const std::string& listen, const std::string& token) {
  clearrig::web::ServerOptions o;
  o.db_path = db;
  o.listen = listen;
  o.token = token;
  g_serve_stop = false;
  std::signal(SIGINT, OnServeSignal);
  std::signal(SIGTERM, OnServeSignal);
  const int rc = clearrig::web::ServeForever(o, g_serve_stop, std::cout);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  return rc;
}

void RegisterServeCommand(CLI::App& app) {
  AddCommand(app, "serve", "Serve the results in a database as JSON (/api/v1) and the dashboard (/)", [](CLI::App* cmd) {
    auto db = std::make_shared<std::string>("clearance.db");
    auto listen = std::make_shared<std::string>("127.0.0.1:8080");
    auto token = std::make_shared<std::string>();
    cmd->add_option("--db", *db, "SQLite database path")->capture_default_str();
    cmd->add_option("--listen", *listen, "HOST:PORT (loopback unless --token is given)")->capture_default_str();
    cmd->add_option("--token", *token, "Bearer token required on every request (needed off loopback)");
    return [db, listen, token] { return ServeUntilSignal(*db, *listen, *token); };
  });
}

}  // namespace clearance::cli
