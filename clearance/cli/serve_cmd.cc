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
int ServeUntilSignal(const clearrig::web::ServerOptions& o) {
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
    auto o = std::make_shared<clearrig::web::ServerOptions>();
    o->db_path = "clearance.db";
    cmd->add_option("--db", o->db_path, "SQLite database path")->capture_default_str();
    cmd->add_option("--listen", o->listen, "HOST:PORT (off loopback: --token and TLS, or --insecure)")->capture_default_str();
    cmd->add_option("--token", o->token, "Bearer token required on every request (needed off loopback)");
    cmd->add_option("--tls-cert", o->tls_cert, "PEM certificate: serve HTTPS (with --tls-key; needed off loopback)");
    cmd->add_option("--tls-key", o->tls_key, "PEM private key of --tls-cert");
    cmd->add_flag("--insecure", o->insecure, "allow plain HTTP off loopback (the token is still required)");
    return [o] { return ServeUntilSignal(*o); };
  });
}

}  // namespace clearance::cli
