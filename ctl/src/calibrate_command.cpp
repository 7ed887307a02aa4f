#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <mutex>
#include <optional>
#include <random>
#include <thread>

#include <fmt/format.h>
#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>

#include "uwb/dds/status_text.hpp"
#include <uwb_msgs/msg/CalibrationCommandPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationStatusPubSubTypes.h>

#include "commands.hpp"
#include "message_format.hpp"
#include "uwb/app/cli.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/stamp.hpp"
#include "uwb/dds/writer.hpp"

namespace uwb::ctl {
namespace {
namespace msg = uwb_msgs::msg;
namespace st = msg::CalibrationStatus_Constants;
using Clock = std::chrono::steady_clock;

uint32_t new_request_id() {
  std::random_device rd;
  const auto t = static_cast<uint64_t>(std::chrono::system_clock::now().time_since_epoch().count());
  uint32_t id = static_cast<uint32_t>(rd()) ^ static_cast<uint32_t>(t) ^ static_cast<uint32_t>(::getpid());
  return id == 0 ? 1 : id;
}

}  // namespace

int run_calibrate(CtlOptions& options, const CalibrateOptions& c) {
  const dds::ParticipantOptions po = participant_options_for(options);
  dds::Participant participant(po);
  std::mutex mutex;
  const uint32_t request = new_request_id();
  std::optional<msg::CalibrationStatus> last;
  std::optional<msg::AnchorMap> map;
  dds::Writer<msg::CalibrationCommandPubSubType> commands(participant, dds::kCalibrationCommand);
  dds::Reader<msg::CalibrationStatusPubSubType> statuses(participant, dds::kCalibrationStatusLog,
                                                         [&](const msg::CalibrationStatus& s) {
                                                           if (s.request_id() != request) return;
                                                           std::lock_guard<std::mutex> l(mutex);
                                                           last = s;
                                                         });
  dds::Reader<msg::AnchorMapPubSubType> maps(participant, dds::kAnchors, [&](const msg::AnchorMap& m) {
    if (m.request_id() != request) return;
    std::lock_guard<std::mutex> l(mutex);
    map = m;
  });

  const auto deadline = Clock::now() + std::chrono::milliseconds(static_cast<long>(c.timeout_s * 1000));
  const auto match_deadline = std::min(deadline, Clock::now() + std::chrono::seconds(10));
  while (commands.matched_readers() == 0 || statuses.matched_writers() == 0) {
    if (Clock::now() >= match_deadline || !app::sleep_unless_stopped(std::chrono::milliseconds(20))) {
      std::fprintf(stderr, "uwb_ctl: no calibrator on domain %d (nobody reads /uwb/calibration/command or writes "
                           "/uwb/calibration/status)\n", po.domain_id);
      return 1;
    }
  }
  // START is volatile: the bridge executes it too, and it may be discovered after the calibrator.
  // Give discovery a moment: until the number of command readers was steady for 500 ms (at most 2 s).
  {
    const auto settle_until = Clock::now() + std::chrono::seconds(2);
    int seen = commands.matched_readers();
    auto steady_since = Clock::now();
    while (Clock::now() < settle_until && Clock::now() - steady_since < std::chrono::milliseconds(500)) {
      if (!app::sleep_unless_stopped(std::chrono::milliseconds(20))) return 1;
      const int now_seen = commands.matched_readers();
      if (now_seen != seen) {
        seen = now_seen;
        steady_since = Clock::now();
      }
    }
  }
  msg::CalibrationCommand cmd;
  cmd.header(dds::make_header(options.network));
  cmd.command(msg::CalibrationCommand_Constants::START);
  cmd.request_id(request);
  cmd.measurements_per_pair(static_cast<uint16_t>(c.measurements));
  if (!commands.publish(cmd)) {
    std::fprintf(stderr, "uwb_ctl: START could not be sent\n");
    return 1;
  }
  std::printf("START sent, request %u, domain %d\n", request, po.domain_id);
  std::fflush(stdout);
  const bool tty = ::isatty(1) == 1;
  std::string shown;
  std::optional<Clock::time_point> done_at;
  while (true) {
    std::optional<msg::CalibrationStatus> s;
    std::optional<msg::AnchorMap> m;
    {
      std::lock_guard<std::mutex> l(mutex);
      s = last;
      m = map;
    }
    if (s) {
      const std::string line = fmt::format("{:<9} {}", dds::calibration_state_name(s->state()), dds::progress_bar_percent(s->progress(), 20));
      if (line != shown) {
        if (tty)
          std::printf("\r\033[K%s", line.c_str());
        else
          std::printf("%s\n", line.c_str());
        std::fflush(stdout);
        shown = line;
      }
      if (s->state() == st::FAILED) {
        std::printf("%scalibration FAILED: %s\n", tty ? "\n" : "", s->message().c_str());
        return 1;
      }
      if (s->state() == st::DONE && !done_at) done_at = Clock::now();
    }
    if (done_at && m) {
      std::printf("%s%s", tty ? "\n" : "", format_map_table(*m).c_str());
      return 0;
    }
    if (done_at && Clock::now() - *done_at > std::chrono::seconds(3)) {
      std::printf("%suwb_ctl: DONE, but the map of request %u did not arrive\n", tty ? "\n" : "", request);
      return 1;
    }
    if (Clock::now() >= deadline) {
      std::printf("%suwb_ctl: timeout: no DONE or FAILED for request %u within %.1f s\n", tty ? "\n" : "", request,
                  c.timeout_s);
      return 1;
    }
    if (!app::sleep_unless_stopped(std::chrono::milliseconds(20))) {
      msg::CalibrationCommand abort;
      abort.header(dds::make_header(options.network));
      abort.command(msg::CalibrationCommand_Constants::ABORT);
      abort.request_id(request);
      commands.publish(abort);
      std::printf("%suwb_ctl: interrupted: ABORT sent for request %u\n", tty ? "\n" : "", request);
      std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let the ABORT go out
      return 1;
    }
  }
}

}  // namespace uwb::ctl
