#include "uwb/calibrator_node/calibrator_node.hpp"

#include <filesystem>

#include <spdlog/spdlog.h>

#include "uwb/calibrator_node/calibrator_health.hpp"
#include "uwb/calibrator_node/map_message.hpp"
#include "uwb/calibrator_node/round_pairs.hpp"
#include "uwb/dds/convert.hpp"
#include "uwb/dds/stamp.hpp"
#include "uwb/dds/tag_updates.hpp"
#include "uwb/dds/topics.hpp"

namespace uwb::calibrator_node {

namespace msg = uwb_msgs::msg;
namespace st = msg::CalibrationStatus_Constants;
namespace cmd = msg::CalibrationCommand_Constants;

namespace {

// The state file's map; a broken file must not stop calibration: it is kept aside, and the
// calibrator starts as if there were none.
std::optional<StoredMap> read_state(const std::string& path) {
  if (path.empty()) return std::nullopt;
  try {
    return load_state(path);
  } catch (const std::runtime_error& e) {
    spdlog::error("{}; starting without a previous map", e.what());
    std::error_code ec;
    std::filesystem::rename(path, path + ".broken", ec);
    return std::nullopt;
  }
}

}  // namespace

CalibratorNode::CalibratorNode(dds::Participant& participant, const config::Deployment& deployment)
    : deployment_(deployment),
      specs_(anchor_specs(deployment)),
      solver_(calibration_options(deployment)),
      keeper_(deployment),
      coordinator_(coordinator_options(deployment), Clock::now()),
      status_writer_(participant, dds::kCalibrationStatus),
      map_writer_(participant, dds::kAnchors),
      command_writer_(participant, dds::kCalibrationCommand),
      viz_(participant, deployment),
      odometry_(deployment.uses_odometry() ? std::make_unique<OdometryLink>(participant, deployment, &viz_) : nullptr) {
  start();
  // Before the timer thread: a writer that cannot be created throws while nothing runs yet.
  diagnostics_ = std::make_unique<dds::DiagnosticsPublisher>(participant, deployment_.network,
                                                             [this] { return diagnostics(); });
  timer_ = std::thread([this] { run_timer(); });
  command_reader_ = std::make_unique<dds::Reader<msg::CalibrationCommandPubSubType>>(
      participant, dds::kCalibrationCommand, [this](const msg::CalibrationCommand& c) { on_command(c); });
  // On the receive thread: most of what comes is streamed tag ranges (a few microseconds each, a
  // refinement now and then); a round is solved there too, and its state written to the page cache.
  range_reader_ = std::make_unique<dds::Reader<msg::RangeArrayPubSubType>>(
      participant, dds::kRanges, [this](const msg::RangeArray& r) { on_ranges(r); }, dds::Delivery::InListener);
  diagnostics_reader_ = std::make_unique<dds::Reader<diagnostic_msgs::msg::DiagnosticArrayPubSubType>>(
      participant, dds::kDiagnostics, [this](const diagnostic_msgs::msg::DiagnosticArray& d) { on_diagnostics(d); });
}

CalibratorNode::~CalibratorNode() {
  command_reader_.reset();
  range_reader_.reset();
  diagnostics_reader_.reset();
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
  return coordinator_.stats();
}

std::optional<OdometryStats> CalibratorNode::odometry_stats() const {
  if (!odometry_) return std::nullopt;
  return odometry_->stats();
}

// The first map: the state file's (republished), else the survey (every anchor has a position:
// tags are fixed at once, and rounds and the tags' ranges refine it), else none until a round.
void CalibratorNode::start() {
  const std::string& path = deployment_.calibrator.state_file;
  std::string note;
  std::unique_lock<std::mutex> in_order(publish_mutex_);
  const std::optional<StoredMap> first = keeper_.start(read_state(path), dds::wall_now_s(), note);
  const bool restored = note == "restored";
  if (!restored && !note.empty()) spdlog::warn("{}: {}; starting without a previous map", path, note);
  locked([&] {
    if (restored) coordinator_.map_restored(first->calibration_id, Clock::now());
    else coordinator_.stats().calibration_id = keeper_.last_id();
  });
  if (!first) {
    in_order.unlock();
    publish_status(0, st::IDLE, 0.0f, "");
    return;
  }
  if (restored) publish_map(*first);  // the state file holds it already
  else keep_and_publish(*first);
  in_order.unlock();
  const std::string id = std::to_string(first->calibration_id);
  spdlog::info("map {} {}", id, restored ? "restored from " + path : "from the deployment's surveyed positions");
  if (restored) publish_status(first->request_id, st::DONE, 1.0f, "restored from " + path);
  else publish_status(0, st::IDLE, 0.0f, "map " + id + " from the surveyed positions");
}

void CalibratorNode::on_command(const msg::CalibrationCommand& c) {
  const auto now = Clock::now();
  carry_out(locked([&] {
    if (c.command() == cmd::START) return coordinator_.on_start(c.request_id(), c.measurements_per_pair(), now);
    if (c.command() == cmd::ABORT) return coordinator_.on_abort(c.request_id());
    return coordinator_.on_unknown_command(c.command(), c.request_id());
  }));
}

void CalibratorNode::on_diagnostics(const diagnostic_msgs::msg::DiagnosticArray& diagnostics) {
  const auto now = Clock::now();
  const std::vector<dds::Diagnostic> statuses = dds::from_diagnostic_array(diagnostics);
  locked([&] {
    for (const dds::Diagnostic& status : statuses) coordinator_.on_diagnostic(status, now);
  });
}

void CalibratorNode::on_ranges(const msg::RangeArray& ranges) {
  if (ranges.round() == 0) on_tag_ranges(ranges);
  else on_round(ranges);
}

// Streamed tag ranges: one tag update per tag (initiator) in the sample, into the map's belief; a
// refined map that passed its trial goes out as an ordinary map (request 0, the next
// calibration_id), and while no round is in progress a DONE status of request 0 says so.
void CalibratorNode::on_tag_ranges(const msg::RangeArray& ranges) {
  if (!keeper_.refines()) return;
  std::vector<calibration::TagUpdate> updates;
  dds::group_tag_updates(ranges, updates);
  for (const calibration::TagUpdate& update : updates) {
    std::string note;
    std::unique_lock<std::mutex> in_order(publish_mutex_);
    const std::optional<StoredMap> map = keeper_.on_tag_update(update, dds::wall_now_s(), note);
    if (!map) {
      in_order.unlock();
      if (!note.empty()) spdlog::info("{} (not published)", note);
      continue;
    }
    keep_and_publish(*map);
    in_order.unlock();
    const bool idle = locked([&] {
      coordinator_.stats().calibration_id = map->calibration_id;
      return coordinator_.phase() == Coordinator::Phase::Idle;
    });
    spdlog::info("map {}: {}", map->calibration_id, note);
    if (idle) publish_status(0, st::DONE, 1.0f, "map " + std::to_string(map->calibration_id) + ": " + note);
  }
}

void CalibratorNode::on_round(const msg::RangeArray& round) {
  const std::vector<calibration::PairRange> pairs = round_pairs(round);
  if (pairs.empty()) return;
  const double stamp_s = dds::to_seconds(round.header().stamp());
  const Coordinator::Actions taken =
      locked([&] { return coordinator_.on_round(round.round(), stamp_s, dds::wall_now_s()); });
  if (!taken.solve) return;
  carry_out(taken);  // SOLVING
  const RoundPrior prior = keeper_.round_prior(stamp_s, dds::wall_now_s());
  calibration::Result result;
  {
    std::lock_guard<std::mutex> solve_lock(solve_mutex_);
    result = solver_.calibrate(specs_, pairs, prior.positions.empty() ? nullptr : &prior.positions, &prior.offsets);
  }
  finish_round(round.round(), *taken.solve, pairs, stamp_s, std::move(result));
}

// The map is kept and published before DONE, so that whoever waits for DONE finds it.
void CalibratorNode::finish_round(uint32_t round, uint32_t request_id, const std::vector<calibration::PairRange>& pairs,
                                  double stamp_s, calibration::Result result) {
  std::optional<StoredMap> map;
  std::unique_lock<std::mutex> in_order(publish_mutex_);
  if (result.ok) {
    std::string fused;
    map = keeper_.accept_round(pairs, result, request_id, stamp_s, dds::wall_now_s(), fused);
    if (!fused.empty() && map) result.notes.push_back(fused);
    if (!map) {
      result.ok = false;
      result.reason = fused;
    }
  }
  const std::string note = result.ok ? done_note(result) : result.reason;
  const Coordinator::Actions done = locked([&] {
    coordinator_.stats().ranges_dropped +=
        result.input.dropped_invalid + result.input.dropped_unknown_id + result.input.dropped_self;
    if (map) coordinator_.stats().calibration_id = map->calibration_id;
    return coordinator_.on_solved(request_id, map.has_value(), note, Clock::now());
  });
  if (map) keep_and_publish(*map);
  in_order.unlock();
  carry_out(done);
  if (!map) {
    spdlog::warn("round {} (request {}) not solved: {}", round, request_id, note);
    return;
  }
  spdlog::info("map {} from round {} (request {}): residual {:.3f} m, {} iterations{}{}", map->calibration_id, round,
               request_id, result.residual_rms_m, result.iterations, note.empty() ? "" : "; ", note);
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
}

void CalibratorNode::publish_map(const StoredMap& map) {
  const msg::AnchorMap message = to_message(map, deployment_.network);
  map_writer_.publish(message);
  viz_.on_map(map, message.header().stamp(), false);  // markers and /tf
  if (odometry_) odometry_->on_map(map);
}

void CalibratorNode::run_timer() {
  while (wait_tick()) {
    const auto now = Clock::now();
    const std::string due = odometry_ ? odometry_->tick(now) : std::string();  // publishes the propagated map
    const int readers = command_writer_.matched_readers();
    carry_out(locked([&] { return coordinator_.on_tick(now, readers, due); }));
  }
}

bool CalibratorNode::wait_tick() {
  std::unique_lock<std::mutex> lock(mutex_);
  wake_.wait_for(lock, std::chrono::milliseconds(100), [this] { return stopping_; });
  return !stopping_;
}

void CalibratorNode::carry_out(const Coordinator::Actions& actions) {
  for (const Coordinator::Status& s : actions.statuses)
    publish_status(s.request_id, static_cast<uint8_t>(s.state), s.progress, s.message);
  if (actions.send_start) request_round();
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
  f.now_s = dds::wall_now_s();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    f.phase = coordinator_.phase_name();
    f.stats = coordinator_.stats();
    f.last_failure = last_failure_;
  }
  f.map = keeper_.current();
  f.keeper = keeper_.stats();
  return {calibrator_health(f)};
}

}  // namespace uwb::calibrator_node
