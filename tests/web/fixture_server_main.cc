// web_fixture_server: fills a fresh database with the web tests' demo data and serves it until
// SIGINT/SIGTERM, for looking at the dashboard by hand and for the examples in docs/api.md.
// Usage: web_fixture_server DB_PATH [LISTEN]   (LISTEN defaults to 127.0.0.1:8080)

#include <atomic>
#include <csignal>
#include <iostream>

#include "db/sqlite_store.h"
#include "tests/web/web_fixture.h"
#include "web/server.h"

namespace {
std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: web_fixture_server DB_PATH [LISTEN]\n";
    return 2;
  }
  std::filesystem::remove(argv[1]);
  {
    clearrig::db::SqliteStore store(argv[1]);
    const auto ids = clearrig::web::testing::FillDemo(store);
    std::cout << "campaign " << ids.campaign << " poly " << ids.poly << " grid " << ids.grid
              << " prob " << ids.prob << " mu " << ids.mu << " hil " << ids.hil << " hil_run "
              << ids.hil_run << std::endl;
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  clearrig::web::ServerOptions o;
  o.db_path = argv[1];
  if (argc > 2) o.listen = argv[2];
  return clearrig::web::ServeForever(o, g_stop, std::cout);
}
