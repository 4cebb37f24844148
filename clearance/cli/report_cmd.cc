// `clearance report DB`: the clearance report as one self-contained HTML file (and a PDF
// printed by headless Chromium), docs/report.md.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "clearance/cli/command.h"
#include "clearance/compare/compare.h"
#include "clearance/util/log.h"
#include "db/sqlite_util.h"
#include "web/assets.h"
#include "web/http_error.h"
#include "web/reader_pool.h"
#include "web/report.h"

#ifndef CLEARRIG_VERSION
#define CLEARRIG_VERSION "0.0.0"
#endif
#ifndef CLEARRIG_BUILD_INFO
#define CLEARRIG_BUILD_INFO "unknown build"
#endif

namespace clearance::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string UtcNow() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string HostName() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof(buf) - 1) != 0) return "unknown host";
  return buf;
}

// Campaign ids named by id or name ("" = the newest), in the order given.
std::vector<std::int64_t> SelectCampaigns(clearrig::web::DataSource& data, const std::string& db,
                                          const std::vector<std::string>& wanted, bool all) {
  // Every campaign of the file, newest first (the list is paged at 500).
  json items = json::array();
  for (std::int64_t offset = 0;; offset += 500) {
    const json page = data.ListCampaigns(500, offset);
    for (const json& c : page["items"]) items.push_back(c);
    if (page["items"].size() < 500 || static_cast<std::int64_t>(items.size()) >= page["total"].get<std::int64_t>()) break;
  }
  if (items.empty()) return {};
  std::vector<std::int64_t> ids;
  if (all) {
    for (auto it = items.rbegin(); it != items.rend(); ++it) ids.push_back((*it)["id"].get<std::int64_t>());
    return ids;
  }
  if (wanted.empty()) return {items[0]["id"].get<std::int64_t>()};
  for (const std::string& w : wanted) {
    bool found = false;
    for (const json& c : items)
      if (std::to_string(c["id"].get<std::int64_t>()) == w || c["name"].get<std::string>() == w) {
        ids.push_back(c["id"].get<std::int64_t>());
        found = true;
        break;
      }
    if (!found) {
      std::string known;
      for (const json& c : items) known += (known.empty() ? "" : ", ") + std::to_string(c["id"].get<std::int64_t>()) + " '" + c["name"].get<std::string>() + "'";
      throw std::invalid_argument("report: results database '" + db + "' has no campaign '" + w +
                                  "' (campaigns, newest first: " + known + ")");
    }
  }
  return ids;
}

// Prints `html` to `pdf` with headless Chromium; returns false (with the reason) when it cannot.
// `text` as one single-quoted shell word.
std::string ShellQuote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// A file: URL of an absolute path (the characters a URL gives meaning to percent-encoded).
std::string FileUrl(const std::string& path) {
  std::string out = "file://";
  for (char c : path) {
    if (c == '%' || c == '#' || c == '?' || c == ' ') {
      char buf[4];
      std::snprintf(buf, sizeof(buf), "%%%02X", static_cast<unsigned char>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}

bool PrintPdf(const std::string& html, const std::string& pdf, std::string* why) {
  const char* candidates[] = {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"};
  std::string browser;
  for (const char* c : candidates)
    if (fs::exists(c)) {
      browser = c;
      break;
    }
  if (browser.empty()) {
    *why = "no headless Chromium found (/usr/bin/chromium); install the 'chromium' package for --pdf";
    return false;
  }
  const fs::path profile = fs::temp_directory_path() / ("clearrig-report-" + std::to_string(::getpid()));
  const std::string cmd = "timeout 120 " + browser +
                          " --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking"
                          " --disable-component-update --disable-sync --disable-extensions --disable-default-apps"
                          " --no-pdf-header-footer --user-data-dir=" + ShellQuote(profile.string()) +
                          " --print-to-pdf=" + ShellQuote(fs::absolute(pdf).string()) + " " +
                          ShellQuote(FileUrl(fs::absolute(html).string())) + " >/dev/null 2>&1";
  fs::remove(pdf);
  const int rc = std::system(cmd.c_str());
  std::error_code ec;
  fs::remove_all(profile, ec);
  if (rc != 0 || !fs::exists(pdf) || fs::file_size(pdf) == 0) {
    *why = "Chromium did not print the PDF (exit status " + std::to_string(rc) + ")";
    return false;
  }
  return true;
}

}  // namespace

int WriteReport(const ReportArgs& a) {
  if (!fs::exists(a.db)) throw std::invalid_argument("report: results database '" + a.db + "' does not exist");
  if (a.all && !a.campaigns.empty()) throw std::invalid_argument("report: --all and --campaign exclude each other");
  // The database is never written: the report may not land on it (or its WAL).
  std::error_code same;
  for (const std::string& target : {a.out, a.pdf})
    for (const char* suffix : {"", "-wal", "-shm"})
      if (!target.empty() && fs::exists(target) && fs::equivalent(target, a.db + suffix, same))
        throw std::invalid_argument("report: '" + target + "' is the results database" + (suffix[0] != 0 ? " " + std::string(suffix) + " file" : std::string()) +
                                    "; write the report elsewhere");
  std::string html;
  try {
    // An older schema is read through an upgraded copy, as `compare` reads a baseline.
    const compare::ReadablePath readable(a.db);
    std::shared_ptr<clearrig::web::DataSource> data = clearrig::web::MakeReaderPool(readable.path(), 1);
    const auto ids = SelectCampaigns(*data, a.db, a.campaigns, a.all);
    std::map<std::int64_t, json> baseline;
    if (!a.baseline.empty()) {
      if (ids.size() != 1)
        throw std::invalid_argument("report: --baseline compares one campaign; " + std::to_string(ids.size()) +
                                    " selected");
      const compare::StoredRun base = compare::LoadRun(compare::ParseRunRef(a.baseline));
      const compare::StoredRun cand = compare::LoadRun(compare::RunRef{a.db, std::to_string(ids[0])});
      baseline[ids[0]] = compare::CompareRuns(base, cand, compare::CompareOptions{});
    }
    const clearrig::web::Asset* css = clearrig::web::FindAsset("/style.css");
    clearrig::web::ReportProvenance p;
    p.database = a.db;
    p.version = CLEARRIG_VERSION;
    p.build = CLEARRIG_BUILD_INFO;
    p.host = HostName();
    p.generated_utc = UtcNow();
    html = clearrig::web::ReportDocument(*data, ids, p, baseline, css ? std::string(css->data) : std::string());
  } catch (const clearrig::web::HttpError& e) {
    // The reader pool names a damaged file this way; it is bad input like any other.
    if (e.code() == "damaged_database") throw clearrig::db::CorruptError(e.what());
    throw;
  }
  const fs::path tmp = a.out + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::invalid_argument("report: cannot write '" + a.out + "'");
    out << html;
    if (!out.flush()) {
      out.close();
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error("report: writing '" + a.out + "' failed");
    }
  }
  fs::rename(tmp, a.out);
  std::cout << "report: wrote " << a.out << " (" << html.size() << " bytes)" << std::endl;
  if (!a.pdf.empty()) {
    std::string why;
    if (!PrintPdf(a.out, a.pdf, &why)) {
      std::cerr << "clearance: report: no PDF: " << why << "\n";
      return kExitFailure;
    }
    std::cout << "report: wrote " << a.pdf << std::endl;
  }
  return kExitOk;
}

void RegisterReportCommand(CLI::App& app) {
  AddCommand(app, "report",
             "Write the clearance report of stored campaigns: one self-contained HTML file, and a PDF "
             "printed by headless Chromium",
             [](CLI::App* cmd) {
               auto a = std::make_shared<ReportArgs>();
               cmd->add_option("db", a->db, "Results database")->required();
               cmd->add_option("--campaign", a->campaigns,
                               "Campaign id or name to report (repeatable; default: the newest)");
               cmd->add_flag("--all", a->all, "Report every campaign of the database, oldest first");
               cmd->add_option("--out", a->out, "HTML file to write")->required();
               cmd->add_option("--pdf", a->pdf, "Also print the report to this PDF (needs chromium)");
               cmd->add_option("--baseline", a->baseline,
                               "Compare with this baseline run, DB[:CAMPAIGN] (one reported campaign only)");
               return [a]() -> int { return WriteReport(*a); };
             });
}

}  // namespace clearance::cli
