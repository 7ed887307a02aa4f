// uwb_ctl calibrate: START that is never lost, then the progress, then the map.
//
// /uwb/calibration/command is volatile: a START published before a reader has matched is gone.
// So START is repeated (same request_id; the calibrator and the bridge take it once) until both
// have answered: the calibrator with a status for the request, the origin anchor's bridge on
// /diagnostics with what it did with it ("request 7: written", "... held ..."). A deployment
// whose bridge does not report on /diagnostics (not ours; and --config names no origin device)
// needs only the calibrator's answer, and gets its START after discovery has settled.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <mutex>
#include <optional>
#include <random>
#include <thread>

#include <diagnostic_msgs/msg/DiagnosticArrayPubSubTypes.h>
#include <fmt/format.h>
#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationCommandPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationStatusPubSubTypes.h>

#include "commands.hpp"
#include "message_format.hpp"
#include "uwb/app/cli.hpp"
#include "uwb/dds/diagnostics.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/stamp.hpp"
#include "uwb/dds/status_text.hpp"
#include "uwb/dds/writer.hpp"

namespace uwb::ctl {
namespace {
namespace msg = uwb_msgs::msg;
namespace st = msg::CalibrationStatus_Constants;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr auto kResendPeriod = 250ms;  // START is sent again this often until answered
constexpr auto kAckTimeout = 10s;        // START answered by the calibrator and the origin's bridge
constexpr auto kBridgeSilence = 1500ms;  // no origin bridge on /diagnostics by then: not ours

uint32_t new_request_id() {
  std::random_device rd;
  const auto t = static_cast<uint64_t>(std::chrono::system_clock::now().time_since_epoch().count());
  uint32_t id = static_cast<uint32_t>(rd()) ^ static_cast<uint32_t>(t) ^ static_cast<uint32_t>(::getpid());
  return id == 0 ? 1 : id;
}

// What the readers saw of this request, shared with their threads.
struct Observed {
  std::mutex mutex;
  std::optional<msg::CalibrationStatus> status;
  std::optional<msg::AnchorMap> map;
  bool origin_bridge_seen = false;
  std::string origin_last_start;  // the origin bridge's last_start
  std::string origin_summary;     // "<port>: <message>"
};

void on_diagnostics(Observed& o, const diagnostic_msgs::msg::DiagnosticArray& d) {
  for (const dds::Diagnostic& s : dds::from_diagnostic_array(d)) {
    if (s.value("origin") != "true") continue;
    std::lock_guard<std::mutex> l(o.mutex);
    o.origin_bridge_seen = true;
    o.origin_last_start = s.value("last_start");
    o.origin_summary = s.hardware_id + ": " + s.message;
  }
}

class CalibrateRun {
 public:
  CalibrateRun(CtlOptions& options, const CalibrateOptions& c)
      : options_(options), c_(c), po_(participant_options_for(options)), participant_(po_),
        request_(new_request_id()), deadline_(Clock::now() + std::chrono::milliseconds(static_cast<long>(c.timeout_s * 1000))),
        commands_(participant_, dds::kCalibrationCommand),
        statuses_(participant_, dds::kCalibrationStatusLog,
                  [this](const msg::CalibrationStatus& s) {
                    if (s.request_id() != request_) return;
                    std::lock_guard<std::mutex> l(seen_.mutex);
                    seen_.status = s;
                  }),
        maps_(participant_, dds::kAnchors,
              [this](const msg::AnchorMap& m) {
                if (m.request_id() != request_) return;
                std::lock_guard<std::mutex> l(seen_.mutex);
                seen_.map = m;
              }),
        diagnostics_(participant_, dds::kDiagnostics,
                     [this](const diagnostic_msgs::msg::DiagnosticArray& d) { on_diagnostics(seen_, d); }) {}

  int run() {
    if (!wait_for_calibrator()) return 1;
    if (!send_until_answered()) return 1;
    return follow();
  }

 private:
  bool wait_for_calibrator();
  bool send_until_answered();
  int follow();
  bool show(const msg::CalibrationStatus& s);
  void publish(uint8_t command);
  int interrupted();
  const char* nl() const { return tty_ ? "\n" : ""; }

  CtlOptions& options_;
  const CalibrateOptions c_;
  const dds::ParticipantOptions po_;
  dds::Participant participant_;
  const uint32_t request_;
  const Clock::time_point deadline_;
  const bool tty_ = ::isatty(1) == 1;
  std::string shown_;
  Observed seen_;
  dds::Writer<msg::CalibrationCommandPubSubType> commands_;
  dds::Reader<msg::CalibrationStatusPubSubType> statuses_;
  dds::Reader<msg::AnchorMapPubSubType> maps_;
  dds::Reader<diagnostic_msgs::msg::DiagnosticArrayPubSubType> diagnostics_;
};

bool CalibrateRun::wait_for_calibrator() {
  const auto match_deadline = std::min(deadline_, Clock::now() + 10s);
  while (commands_.matched_readers() == 0 || statuses_.matched_writers() == 0) {
    if (Clock::now() >= match_deadline || !app::sleep_unless_stopped(20ms)) {
      std::fprintf(stderr, "uwb_ctl: no calibrator on domain %d (nobody reads /uwb/calibration/command or writes "
                           "/uwb/calibration/status)\n", po_.domain_id);
      return false;
    }
  }
  // For a bridge that does not answer on /diagnostics: until the number of command readers has
  // been steady for 500 ms (at most 2 s), so that it has most likely matched too.
  const auto settle_until = Clock::now() + 2s;
  int seen = commands_.matched_readers();
  auto steady_since = Clock::now();
  while (Clock::now() < settle_until && Clock::now() - steady_since < 500ms) {
    if (!app::sleep_unless_stopped(20ms)) return false;
    if (const int now_seen = commands_.matched_readers(); now_seen != seen) {
      seen = now_seen;
      steady_since = Clock::now();
    }
  }
  return true;
}

void CalibrateRun::publish(uint8_t command) {
  msg::CalibrationCommand cmd;
  cmd.header(dds::make_header(options_.network));
  cmd.command(command);
  cmd.request_id(request_);
  cmd.measurements_per_pair(static_cast<uint16_t>(c_.measurements));
  commands_.publish(cmd);
}

// START, repeated until the calibrator and the origin's bridge have both answered it. Once the
// calibrator has, START is repeated only for an origin bridge seen on /diagnostics without it.
bool CalibrateRun::send_until_answered() {
  const auto first = Clock::now();
  const auto give_up = std::min(deadline_, first + kAckTimeout);
  const std::string ack = fmt::format("request {}:", request_);
  auto next_send = first;
  int sent = 0;
  while (true) {
    bool calibrator, bridge_seen, bridge_ack;
    {
      std::lock_guard<std::mutex> l(seen_.mutex);
      calibrator = seen_.status.has_value();
      bridge_seen = seen_.origin_bridge_seen;
      bridge_ack = seen_.origin_last_start.rfind(ack, 0) == 0;
    }
    const auto now = Clock::now();
    const bool want_bridge = bridge_seen || options_.origin_port.has_value();
    if (calibrator && (bridge_ack || (!want_bridge && now - first >= kBridgeSilence))) break;
    if (now >= give_up) {
      std::lock_guard<std::mutex> l(seen_.mutex);
      const std::string who = !calibrator ? "the calibrator"
                              : bridge_seen ? "the origin anchor's bridge (" + seen_.origin_summary + ")"
                                            : "the origin anchor's bridge (no uwb_bridge reported " +
                                                  options_.origin_port.value_or("it") + " on /diagnostics)";
      std::fprintf(stderr, "uwb_ctl: START (request %u) not answered within %.1f s by %s\n", request_,
                   std::chrono::duration<double>(give_up - first).count(), who.c_str());
      return false;
    }
    if (now >= next_send && (!calibrator || (want_bridge && !bridge_ack))) {
      publish(msg::CalibrationCommand_Constants::START);
      ++sent;
      next_send = now + kResendPeriod;
    }
    if (!app::sleep_unless_stopped(10ms)) {
      interrupted();
      return false;
    }
  }
  const std::string times = sent > 1 ? fmt::format(" (sent {} times before it was answered)", sent) : "";
  std::printf("START sent, request %u, domain %d%s\n", request_, po_.domain_id, times.c_str());
  std::fflush(stdout);
  return true;
}

// Shows a status line; true when the request has ended (FAILED).
bool CalibrateRun::show(const msg::CalibrationStatus& s) {
  const std::string line =
      fmt::format("{:<9} {}", dds::calibration_state_name(s.state()), dds::progress_bar_percent(s.progress(), 20));
  if (line != shown_) {
    if (tty_)
      std::printf("\r\033[K%s", line.c_str());
    else
      std::printf("%s\n", line.c_str());
    std::fflush(stdout);
    shown_ = line;
  }
  if (s.state() != st::FAILED) return false;
  std::printf("%scalibration FAILED: %s\n", nl(), s.message().c_str());
  return true;
}

int CalibrateRun::follow() {
  std::optional<Clock::time_point> done_at;
  while (true) {
    std::optional<msg::CalibrationStatus> s;
    std::optional<msg::AnchorMap> m;
    {
      std::lock_guard<std::mutex> l(seen_.mutex);
      s = seen_.status;
      m = seen_.map;
    }
    if (s && show(*s)) return 1;
    if (s && s->state() == st::DONE && !done_at) done_at = Clock::now();
    if (done_at && m) {
      std::printf("%s%s", nl(), format_map_table(*m).c_str());
      // The DONE message: NLOS pairs, suspects and their grown covariance, the devices' offsets.
      if (!s->message().empty()) std::printf("notes: %s\n", s->message().c_str());
      return 0;
    }
    if (done_at && Clock::now() - *done_at > 3s) {
      std::printf("%suwb_ctl: DONE, but the map of request %u did not arrive\n", nl(), request_);
      return 1;
    }
    if (Clock::now() >= deadline_) {
      std::printf("%suwb_ctl: timeout: no DONE or FAILED for request %u within %.1f s\n", nl(), request_, c_.timeout_s);
      return 1;
    }
    if (!app::sleep_unless_stopped(20ms)) return interrupted();
  }
}

int CalibrateRun::interrupted() {
  publish(msg::CalibrationCommand_Constants::ABORT);
  std::printf("%suwb_ctl: interrupted: ABORT sent for request %u\n", nl(), request_);
  std::this_thread::sleep_for(200ms);  // let the ABORT go out
  return 1;
}

}  // namespace

int run_calibrate(CtlOptions& options, const CalibrateOptions& c) { return CalibrateRun(options, c).run(); }

}  // namespace uwb::ctl
