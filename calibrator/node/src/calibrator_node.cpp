#include "uwb/calibrator_node/calibrator_node.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "uwb/calibrator_node/calibrator_health.hpp"
#include "uwb/calibrator_node/map_message.hpp"
#include "uwb/calibrator_node/round_pairs.hpp"
#include "uwb/dds/convert.hpp"
#include "uwb/dds/stamp.hpp"
#include "uwb/dds/topics.hpp"

namespace uwb::calibrator_node {

namespace msg = uwb_msgs::msg;
namespace st = msg::CalibrationStatus_Constants;
namespace cmd = msg::CalibrationCommand_Constants;

std::vector<calibration::AnchorSpec> anchor_specs(const config::Deployment& deployment) {
  std::vector<calibration::AnchorSpec> specs;
  for (const auto& a : deployment.anchors) {
    calibration::AnchorSpec s;
    s.id = a.id;
    s.height = a.height;
    s.position = a.position;
    s.fixed = a.fixed;
    specs.push_back(s);
  }
  return specs;
}

calibration::Options calibration_options(const config::Deployment& deployment) {
  calibration::Options o;
  o.method = deployment.calibrator.method == config::CalibrationMethod::Paper ? calibration::Method::Paper
                                                                              : calibration::Method::Robust;
  o.dimensions = deployment.calibrator.dimensions;
  o.estimate_bias = deployment.calibrator.estimate_bias;
  o.systematic_sigma_m = deployment.range_model.systematic_sigma_m;
  o.offset_sigma_m = deployment.range_model.offset_sigma_m;
  o.refuse_ambiguous_outliers = deployment.calibrator.refuse_ambiguous_outliers;
  return o;
}

CalibratorNode::CalibratorNode(dds::Participant& participant, const config::Deployment& deployment)
    : deployment_(deployment),
      specs_(anchor_specs(deployment)),
      solver_(calibration_options(deployment)),
      status_writer_(participant, dds::kCalibrationStatus),
      map_writer_(participant, dds::kAnchors),
      command_writer_(participant, dds::kCalibrationCommand),
      viz_(participant, deployment),
      odometry_(deployment.uses_odometry() ? std::make_unique<OdometryLink>(participant, deployment, &viz_) : nullptr),
      command_reader_(participant, dds::kCalibrationCommand,
                      [this](const msg::CalibrationCommand& c) { on_command(c); }),
      // On the receive thread: most of what comes is streamed tag ranges, dropped at once; a round
      // is solved (CPU only, <= 20 ms at 64 anchors) and its state written to the page cache.
      range_reader_(participant, dds::kRanges, [this](const msg::RangeArray& r) { on_round(r); },
                    dds::Delivery::InListener),
      diagnostics_reader_(participant, dds::kDiagnostics,
                          [this](const diagnostic_msgs::msg::DiagnosticArray& d) { on_diagnostics(d); }) {
  restore_state();
  if (!last_map_ && deployment_.calibrator.period_s > 0) {
    // No map yet: the first periodic round comes after a second (discovery), not a whole period.
    last_round_ = Clock::now() - std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>(deployment_.calibrator.period_s - 1.0));
  }
  // Before the timer thread: a writer that cannot be created throws while nothing runs yet.
  diagnostics_ = std::make_unique<dds::DiagnosticsPublisher>(participant, deployment_.network,
                                                             [this] { return diagnostics(); });
  timer_ = std::thread([this] { run_timer(); });
}

CalibratorNode::~CalibratorNode() {
  diagnostics_.reset();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  timer_.join();
}

Stats CalibratorNode::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

std::optional<OdometryStats> CalibratorNode::odometry_stats() const {
  if (!odometry_) return std::nullopt;
  return odometry_->stats();
}

void CalibratorNode::restore_state() {
  const std::string& path = deployment_.calibrator.state_file;
  if (path.empty()) {
    publish_status(0, st::IDLE, 0.0f, "");
    return;
  }
  std::optional<StoredMap> stored;
  try {
    stored = load_state(path);
  } catch (const std::runtime_error& e) {
    // A broken state file must not stop calibration: start from scratch, keep the file aside.
    spdlog::error("{}; starting without a previous map", e.what());
    std::error_code ec;
    std::filesystem::rename(path, path + ".broken", ec);
  }
  if (stored) {
    std::vector<uint16_t> want, have;
    for (const auto& s : specs_) want.push_back(s.id);
    for (const auto& a : stored->anchors) have.push_back(a.id);
    if (want != have) {
      spdlog::warn("{}: its anchors are not this deployment's; starting without a previous map "
                   "(calibration ids continue from {})", path, stored->calibration_id);
      std::lock_guard<std::mutex> lock(mutex_);
      stats_.calibration_id = stored->calibration_id;
      stored.reset();
    }
  }
  if (stored) {
    spdlog::info("restored anchor map {} from {}", stored->calibration_id, path);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last_map_ = stored;
      stats_.calibration_id = stored->calibration_id;
    }
    publish_map(*stored);
    if (odometry_) odometry_->on_map(*stored);
    publish_status(stored->request_id, st::DONE, 1.0f, "restored from " + path);
  } else {
    publish_status(0, st::IDLE, 0.0f, "");
  }
}

double CalibratorNode::expected_round_s(uint16_t mpp) const {
  // The TIERS firmware: every ordered pair waits out a receive timeout (~65 ms) plus its exchanges.
  const double n = static_cast<double>(specs_.size());
  return 0.2 + n * (n - 1.0) * (0.065 + 0.004 * mpp);
}

void CalibratorNode::on_command(const msg::CalibrationCommand& c) {
  std::unique_lock<std::mutex> lock(mutex_);
  ++stats_.commands;
  if (c.command() == cmd::START) {
    if (already_taken(c.request_id())) return;
    // A periodic START (request 0: ours, or the odometry trigger) joins the round being measured;
    // it never supersedes an operator's request.
    if (c.request_id() == 0 && phase_ != Phase::Idle) return;
    const uint16_t mpp = c.measurements_per_pair() != 0 ? c.measurements_per_pair()
                                                        : deployment_.calibrator.measurements_per_pair;
    if (phase_ == Phase::Measuring && request_id_ != c.request_id()) {
      const uint32_t old = request_id_;
      lock.unlock();
      publish_status(old, st::FAILED, 0.0f, fmt::format("superseded by request {}", c.request_id()));
      lock.lock();
      ++stats_.failures;
    }
    start_request(c.request_id(), mpp, lock);
  } else if (c.command() == cmd::ABORT) {
    if (phase_ != Phase::Measuring) return;
    const uint32_t id = request_id_;
    phase_ = Phase::Idle;
    lock.unlock();
    spdlog::info("request {} aborted", id);
    publish_status(id, st::IDLE, 0.0f, fmt::format("aborted by request {}", c.request_id()));
  } else {
    ++stats_.unknown_commands;
    ++stats_.failures;
    lock.unlock();
    spdlog::warn("refused command code {} (request {}): only START (0) and ABORT (1) exist", c.command(),
                 c.request_id());
    publish_status(c.request_id(), st::FAILED, 0.0f,
                   fmt::format("unknown command code {} (expected START=0 or ABORT=1)", c.command()));
  }
}

bool CalibratorNode::already_taken(uint32_t request_id) {
  constexpr std::size_t kRemembered = 32;
  if (request_id == 0) return false;  // the periodic rounds
  if (std::find(taken_requests_.begin(), taken_requests_.end(), request_id) != taken_requests_.end()) {
    ++stats_.repeated_starts;
    return true;
  }
  if (taken_requests_.size() == kRemembered) taken_requests_.erase(taken_requests_.begin());
  taken_requests_.push_back(request_id);
  return false;
}

void CalibratorNode::on_diagnostics(const diagnostic_msgs::msg::DiagnosticArray& diagnostics) {
  const auto now = Clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  for (const dds::Diagnostic& status : dds::from_diagnostic_array(diagnostics)) origin_watch_.on_status(status, now);
}

void CalibratorNode::start_request(uint32_t request_id, uint16_t mpp, std::unique_lock<std::mutex>& lock) {
  phase_ = Phase::Measuring;
  request_id_ = request_id;
  measurements_per_pair_ = mpp;
  measuring_since_ = Clock::now();
  last_round_ = measuring_since_;  // a period starts again from a request
  lock.unlock();
  spdlog::info("request {}: measuring ({} measurements per pair)", request_id, mpp);
  publish_status(request_id, st::MEASURING, 0.0f, "");
  lock.lock();
  wake_.notify_all();
}

namespace {

// What DONE says: the pairs discounted as NLOS, the range offsets, the solver's notes.
std::string done_note(const calibration::Result& result) {
  std::string note;
  if (!result.discounted.empty()) {
    note = fmt::format("{} pair(s) discounted as NLOS:", result.discounted.size());
    for (const auto& d : result.discounted) note += fmt::format(" {}-{} ({:+.2f} m)", d.from, d.to, d.residual_m);
  }
  if (result.bias_estimated) {
    note += fmt::format("{}range bias {:+.3f} m; range offsets:", note.empty() ? "" : "; ", result.bias_m);
    for (const auto& a : result.anchors) note += fmt::format(" {} {:+.3f}", a.id, a.range_offset);
  }
  for (const std::string& n : result.notes) note += (note.empty() ? "" : "; ") + n;  // e.g. the ranges dropped
  return note;
}

}  // namespace

// Out of order or repeated: a round not after the last one taken would publish an older map as
// the newest. A last stamp far ahead of the clock means the clock was stepped back: take it.
// Called with mutex_ held; false: dropped (counted).
bool CalibratorNode::take_round_stamp(const msg::RangeArray& round) {
  const double stamp_s = dds::to_seconds(round.header().stamp());
  const double now_s = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  if (stamp_s > 0.0 && stamp_s <= last_round_stamp_s_ && last_round_stamp_s_ < now_s + 5.0) {
    ++stats_.stale_rounds;
    spdlog::warn("round {} dropped: stamped {:.3f}, not after the last round taken ({:.3f}): out of order or "
                 "repeated", round.round(), stamp_s, last_round_stamp_s_);
    return false;
  }
  if (stamp_s > 0.0) last_round_stamp_s_ = stamp_s;
  return true;
}

void CalibratorNode::on_round(const msg::RangeArray& round) {
  if (round.round() == 0) return;  // streamed tag ranges: the localizer's
  const std::vector<calibration::PairRange> pairs = round_pairs(round);
  if (pairs.empty()) return;

  std::unique_lock<std::mutex> lock(mutex_);
  ++stats_.rounds;
  if (!take_round_stamp(round)) return;
  const uint32_t request_id = phase_ == Phase::Measuring ? request_id_ : 0;
  phase_ = Phase::Solving;
  std::vector<calibration::AnchorPosition> previous;
  if (last_map_)
    for (const auto& a : last_map_->anchors) previous.push_back({a.id, a.position});
  lock.unlock();

  publish_status(request_id, st::SOLVING, 0.9f, "");
  calibration::Result result;
  {
    std::lock_guard<std::mutex> solve_lock(solve_mutex_);
    result = solver_.calibrate(specs_, pairs, previous.empty() ? nullptr : &previous);
  }

  lock.lock();
  last_round_ = Clock::now();
  phase_ = Phase::Idle;
  stats_.ranges_dropped += result.input.dropped_invalid + result.input.dropped_unknown_id + result.input.dropped_self;
  if (!result.ok) {
    ++stats_.failures;
    lock.unlock();
    spdlog::warn("round {} (request {}) not solved: {}", round.round(), request_id, result.reason);
    publish_status(request_id, st::FAILED, 0.0f, result.reason);
    return;
  }
  const StoredMap map = accept_map(result, request_id);
  lock.unlock();
  keep_and_publish(map);
  const std::string note = done_note(result);
  publish_status(request_id, st::DONE, 1.0f, note);
  spdlog::info("map {} from round {} (request {}): residual {:.3f} m, {} iterations{}{}", map.calibration_id,
               round.round(), request_id, result.residual_rms_m, result.iterations, note.empty() ? "" : "; ",
               note);
}

// The next calibration_id for a solved round. Called with mutex_ held.
StoredMap CalibratorNode::accept_map(const calibration::Result& result, uint32_t request_id) {
  StoredMap map;
  map.calibration_id = stats_.calibration_id + 1;
  map.request_id = request_id;
  map.residual_rms = result.residual_rms_m;
  map.stamp_s = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  map.anchors = result.anchors;
  stats_.calibration_id = map.calibration_id;
  ++stats_.maps;
  last_map_ = map;
  return map;
}

// Kept before it is published: a calibrator killed in between must not come back with the map
// before it and then give this calibration_id to another map.
void CalibratorNode::keep_and_publish(const StoredMap& map) {
  if (!deployment_.calibrator.state_file.empty()) {
    try {
      save_state(deployment_.calibrator.state_file, map);
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
    }
  }
  publish_map(map);
  if (odometry_) odometry_->on_map(map);
}

void CalibratorNode::run_timer() {
  const double timeout_s = deployment_.calibrator.round_timeout_s;
  const double period_s = deployment_.calibrator.period_s;
  std::unique_lock<std::mutex> lock(mutex_);
  auto last_progress = Clock::now();
  while (!stopping_) {
    wake_.wait_for(lock, std::chrono::milliseconds(100));
    if (stopping_) break;
    const auto now = Clock::now();
    const bool settled = commands_settled(now);
    if (phase_ == Phase::Measuring) {
      const double elapsed = std::chrono::duration<double>(now - measuring_since_).count();
      if (elapsed > timeout_s) {
        const uint32_t id = request_id_;
        phase_ = Phase::Idle;
        ++stats_.timeouts;
        ++stats_.failures;
        const std::string why = fmt::format("no ranges within {:g} s: {}", timeout_s, origin_watch_.cause(now));
        lock.unlock();
        spdlog::warn("request {}: {}", id, why);
        publish_status(id, st::FAILED, 0.0f, why);
        lock.lock();
      } else if (now - last_progress >= std::chrono::milliseconds(200)) {
        last_progress = now;
        const uint32_t id = request_id_;
        const float progress =
            static_cast<float>(std::min(0.85, 0.85 * elapsed / expected_round_s(measurements_per_pair_)));
        lock.unlock();
        publish_status(id, st::MEASURING, progress, "");
        lock.lock();
      }
    } else if (phase_ == Phase::Idle && period_s > 0 &&
               std::chrono::duration<double>(now - last_round_).count() >= period_s &&
               (settled || std::chrono::duration<double>(now - last_round_).count() >= 2 * period_s)) {
      last_round_ = now;
      lock.unlock();
      request_round();
      lock.lock();
    }
    if (odometry_) {
      lock.unlock();
      const std::string due = odometry_->tick(now);  // publishes the propagated map
      lock.lock();
      if (!due.empty() && phase_ == Phase::Idle && !stopping_ &&
          std::chrono::duration<double>(now - last_round_).count() >= deployment_.calibrator.odometry.min_interval_s) {
        last_round_ = now;
        ++stats_.odometry_triggers;
        lock.unlock();
        spdlog::info("{}: requesting a round", due);
        request_round();
        lock.lock();
      }
    }
  }
}

bool CalibratorNode::commands_settled(Clock::time_point now) {
  // A START reaches every command reader matched when it is written, no later one: wait until some
  // reader besides our own is matched and their number has held for a second (participants still
  // discovering or authenticating, DDS Security's handshakes above all, change it).
  const int readers = command_writer_.matched_readers();
  if (readers != command_readers_) {
    command_readers_ = readers;
    command_readers_since_ = now;
  }
  return readers >= 2 && now - command_readers_since_ >= std::chrono::seconds(1);
}

void CalibratorNode::request_round() {
  msg::CalibrationCommand c;
  c.header(dds::make_header(deployment_.network));
  c.command(cmd::START);
  c.request_id(0);
  c.measurements_per_pair(0);
  command_writer_.publish(c);  // our own reader sees it too, like the bridge does
}

void CalibratorNode::publish_status(uint32_t request_id, uint8_t state, float progress, const std::string& message) {
  msg::CalibrationStatus s;
  s.header(dds::make_header(deployment_.network));
  s.request_id(request_id);
  s.state(state);
  s.progress(progress);
  s.message(message);
  status_writer_.publish(s);
  if (state == st::FAILED || state == st::DONE) {
    std::lock_guard<std::mutex> lock(mutex_);
    last_failure_ = state == st::FAILED ? message : "";
  }
}

std::vector<dds::Diagnostic> CalibratorNode::diagnostics() {
  CalibratorFacts f;
  f.network = deployment_.network;
  f.period_s = deployment_.calibrator.period_s;
  f.now_s = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    f.phase = phase_ == Phase::Idle ? "idle" : phase_ == Phase::Measuring ? "measuring" : "solving";
    f.stats = stats_;
    f.map = last_map_;
    f.last_failure = last_failure_;
  }
  return {calibrator_health(f)};
}

void CalibratorNode::publish_map(const StoredMap& map) {
  const msg::AnchorMap message = to_message(map, deployment_.network);
  map_writer_.publish(message);
  viz_.on_map(map, message.header().stamp(), false);  // markers and /tf
}

}  // namespace uwb::calibrator_node
