#include "rig/dds_self_check.h"

#include <chrono>
#include <exception>

#include "rig/dds_locators.h"

namespace clearrig::rig {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastdds::rtps::LocatorList;
using eprosima::fastrtps::types::ReturnCode_t;

bool DdsSelfCheck(std::ostream& log, const DdsNodeOptions& options) {
  try {
    DdsNodeOptions opt = options;
    if (opt.name == "clearrig") opt.name = "clearrig-selfcheck";
    if (opt.security_role.empty()) opt.security_role = "selfcheck";
    DdsNode node(opt);
    log << "dds: profile " << node.profile_path() << " (" << opt.participant_profile << "), domain "
        << opt.domain << "\n";
    auto writer = node.MakeWriter<idl::PilotCommand>(kTopicSelfCheck);
    auto reader = node.MakeReader<idl::PilotCommand>(kTopicSelfCheck);
    bool all_local = true;
    LocatorList sending;
    if (writer->raw()->get_sending_locators(sending) == ReturnCode_t::RETCODE_OK) {
      for (const auto& l : sending) {
        const bool local = IsLocalLocator(l);
        all_local = all_local && local;
        log << "dds: writer sends from " << LocatorString(l) << (local ? "" : "  NOT LOCAL") << "\n";
      }
    }
    LocatorList listening;
    if (reader->raw()->get_listening_locators(listening) == ReturnCode_t::RETCODE_OK) {
      for (const auto& l : listening) {
        const bool local = IsLocalLocator(l);
        all_local = all_local && local;
        log << "dds: reader listens on " << LocatorString(l) << (local ? "" : "  NOT LOCAL") << "\n";
      }
    }
    if (!writer->WaitForMatched(1, std::chrono::seconds(5))) {
      log << "dds: self-check FAILED: writer and reader did not match within 5 s\n";
      return false;
    }
    idl::PilotCommand sent;
    sent.run_id(42);
    sent.step(7);
    sent.theta_cmd_rad(0.0125);
    sent.throttle_pct(33.0);
    const auto t0 = std::chrono::steady_clock::now();
    if (!writer->Write(sent)) {
      log << "dds: self-check FAILED: write refused\n";
      return false;
    }
    idl::PilotCommand got;
    bool ok = false;
    const auto end = t0 + std::chrono::seconds(5);
    while (!ok && std::chrono::steady_clock::now() < end) {
      if (reader->Wait(std::chrono::milliseconds(100)) && reader->Take(got)) {
        ok = got.run_id() == 42 && got.step() == 7 && got.theta_cmd_rad() == 0.0125 &&
             got.throttle_pct() == 33.0;
      }
    }
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    if (!ok) {
      log << "dds: self-check FAILED: sample did not come back within 5 s\n";
      return false;
    }
    log << "dds: sample round-tripped in " << us << " us\n";
    if (!all_local) {
      log << "dds: self-check FAILED: a locator is outside 127.0.0.1 / shared memory\n";
      return false;
    }
    log << "dds: self-check ok\n";
    return true;
  } catch (const std::exception& e) {
    log << "dds: self-check FAILED: " << e.what() << "\n";
    return false;
  }
}

}  // namespace clearrig::rig
