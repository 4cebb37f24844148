// libFuzzer harness: campaign text -> CampaignSpec or a located error (ParseCampaign: YAML, the
// model incl. user expression and tabulated models, the law, parameters, criteria, stage list,
// the rig: section). The stages' own settings (BuildMethods, clearance/runner) are not fuzzed
// here: that would pull the method libraries into the harness build. docs/ci.md, "Fuzzing".
//
// The documented failure path of ParseCampaign is clearance::InputError (a YAML
// syntax error, a bad key, a bad muparser expression or table, a bad rig: section, ...). Any other
// exception escaping them is a finding: the harness aborts with its type and message, and so do
// a crash and every AddressSanitizer/UBSan report. An InputError must carry a message.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <typeinfo>

#include "clearance/campaign/campaign.h"
#include "clearance/util/error.h"

namespace {

[[noreturn]] void Finding(const char* what, const std::exception* e) {
  std::fprintf(stderr, "fuzz_campaign: %s%s%s%s\n", what, e ? ": " : "",
               e ? typeid(*e).name() : "", e ? (std::string(": ") + e->what()).c_str() : "");
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Campaign files are small; the 100 MB case is a separate check (not fuzzed).
  if (size > 64 * 1024) return -1;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const clearance::CampaignSpec spec = clearance::ParseCampaign(text, "fuzz.yaml");
    if (spec.text != text) Finding("spec.text differs from the input", nullptr);
    if (static_cast<std::size_t>(spec.space.size()) != spec.model_index.size()) Finding("space/model_index sizes differ", nullptr);
  } catch (const clearance::InputError& e) {
    if (std::string(e.what()).empty()) Finding("InputError without a message", &e);
  } catch (const std::exception& e) {
    Finding("undocumented exception", &e);
  } catch (...) {
    Finding("non-std exception", nullptr);
  }
  return 0;
}
