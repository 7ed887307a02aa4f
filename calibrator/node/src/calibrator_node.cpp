#include "uwb/calibrator_node/calibrator_node.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>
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

CoordinatorOptions coordinator_options(const config::Deployment& deployment) {
  CoordinatorOptions o;
  o.period_s = deployment.calibrator.period_s;
  o.round_timeout_s = deployment.calibrator.round_timeout_s;
  o.measurements_per_pair = deployment.calibrator.measurements_per_pair;
  o.odometry_min_interval_s = deployment.calibrator.odometry.min_interval_s;
  o.anchors = deployment.anchors.size();
  return o;
}

CalibratorNode::CalibratorNode(dds::Participant& participant, const config::Deployment& deployment)
    : deployment_(deployment),
      specs_(anchor_specs(deployment)),
      solver_(calibration_options(deployment)),
      refinement_(deployment),
      surveyed_frame_(survey_map(deployment).has_value() &&
                      std::none_of(deployment.anchors.begin(), deployment.anchors.end(),
                                   [](const config::AnchorConfig& a) { return a.fixed; })),
      coordinator_(coordinator_options(deployment), Clock::now()),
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
  return coordinator_.stats();
}

std::optional<OdometryStats> CalibratorNode::odometry_stats() const {
  if (!odometry_) return std::nullopt;
  return odometry_->stats();
}

void CalibratorNode::restore_state() {
  const std::string& path = deployment_.calibrator.state_file;
  if (path.empty()) {
    publish_survey();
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
      coordinator_.stats().calibration_id = stored->calibration_id;
      stored.reset();
    }
  }
  if (stored) {
    spdlog::info("restored anchor map {} from {}", stored->calibration_id, path);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last_map_ = stored;
      coordinator_.map_restored(stored->calibration_id, Clock::now());
    }
    publish_map(*stored);
    if (odometry_) odometry_->on_map(*stored);
    refinement_.on_map(stored->anchors, nullptr);
    publish_status(stored->request_id, st::DONE, 1.0f, "restored from " + path);
  } else {
    publish_survey();
  }
}

// Every anchor has a position (fixed, or a survey with its sigma): that is the first map, so that
// tags are fixed at once; rounds and the tags' ranges refine it.
void CalibratorNode::publish_survey() {
  const auto survey = survey_map(deployment_);
  if (!survey) {
    publish_status(0, st::IDLE, 0.0f, "");
    return;
  }
  std::unique_lock<std::mutex> in_order(publish_mutex_);
  const StoredMap map = locked([&] { return accept_anchors(*survey, 0, 0.0); });
  keep_and_publish(map);
  refinement_.on_map(map.anchors, nullptr);
  in_order.unlock();
  spdlog::info("map {} from the deployment's surveyed positions", map.calibration_id);
  publish_status(0, st::IDLE, 0.0f, "map " + std::to_string(map.calibration_id) + " from the surveyed positions");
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

// Streamed tag ranges: one tag update per tag (initiator) in the sample, for the map's refinement.
void CalibratorNode::on_tag_ranges(const msg::RangeArray& ranges) {
  if (!refinement_.enabled()) return;
  std::vector<calibration::TagUpdate> updates;
  dds::group_tag_updates(ranges, updates);
  for (const calibration::TagUpdate& update : updates) refine_from_tags(update);
}

void CalibratorNode::on_round(const msg::RangeArray& round) {
  if (round.round() == 0) {
    on_tag_ranges(round);
    return;
  }
  const std::vector<calibration::PairRange> pairs = round_pairs(round);
  if (pairs.empty()) return;
  std::vector<calibration::AnchorPosition> previous;
  std::vector<calibration::CarriedOffset> carried, refined = refinement_.carried_offsets();
  const Coordinator::Actions taken = locked([&] {
    Coordinator::Actions a = coordinator_.on_round(round.round(), dds::to_seconds(round.header().stamp()),
                                                   dds::wall_now_s());
    if (a.solve && last_map_) {
      for (const auto& anchor : last_map_->anchors) previous.push_back({anchor.id, anchor.position});
      // The tag refinement's belief keeps the common value's variance, which a refined map's does not.
      const double dt = dds::wall_now_s() - last_map_->stamp_s;
      carried = refined.empty() ? calibration::carry_offsets(last_map_->anchors, dt)
                                : calibration::carry_offsets(std::move(refined), dt);
    }
    return a;
  });
  if (!taken.solve) return;
  carry_out(taken);  // SOLVING
  calibration::Result result;
  {
    std::lock_guard<std::mutex> solve_lock(solve_mutex_);
    result = solver_.calibrate(specs_, pairs, previous.empty() ? nullptr : &previous, &carried);
  }
  if (result.ok && surveyed_frame_) keep_survey_frame(pairs, result);
  finish_round(round.round(), *taken.solve, result);
}

// In a surveyed frame without fixed anchors the round's own map is in the gauge's frame: the map
// published is the round fused with the current one instead (its frame the survey's).
void CalibratorNode::keep_survey_frame(const std::vector<calibration::PairRange>& pairs, calibration::Result& result) {
  std::string note;
  const auto fused = refinement_.fuse_round(pairs, result, note);
  result.notes.push_back(note);
  if (!fused) return;
  result.anchors = *fused;
  result.joint_covariance.resize(0, 0);
}

// The map is kept and published before DONE, so that whoever waits for DONE finds it.
void CalibratorNode::finish_round(uint32_t round, uint32_t request_id, const calibration::Result& result) {
  const std::string note = result.ok ? done_note(result) : result.reason;
  std::optional<StoredMap> map;
  std::unique_lock<std::mutex> in_order(publish_mutex_);
  const Coordinator::Actions done = locked([&] {
    coordinator_.stats().ranges_dropped +=
        result.input.dropped_invalid + result.input.dropped_unknown_id + result.input.dropped_self;
    if (result.ok) map = accept_map(result, request_id);
    return coordinator_.on_solved(request_id, result.ok, note, Clock::now());
  });
  if (!map) {
    in_order.unlock();
    spdlog::warn("round {} (request {}) not solved: {}", round, request_id, result.reason);
    carry_out(done);
    return;
  }
  keep_and_publish(*map);
  if (!surveyed_frame_) refinement_.on_map(result.anchors, &result.joint_covariance);
  in_order.unlock();
  carry_out(done);
  spdlog::info("map {} from round {} (request {}): residual {:.3f} m, {} iterations{}{}", map->calibration_id, round,
               request_id, result.residual_rms_m, result.iterations, note.empty() ? "" : "; ", note);
}

// The next calibration_id for a solved round. Called with mutex_ held.
StoredMap CalibratorNode::accept_map(const calibration::Result& result, uint32_t request_id) {
  return accept_anchors(result.anchors, request_id, result.residual_rms_m);
}

// The next calibration_id for a map (a round's, the survey, a refined one). Called with mutex_ held.
StoredMap CalibratorNode::accept_anchors(const std::vector<calibration::AnchorEstimate>& anchors, uint32_t request_id,
                                         double residual_rms) {
  StoredMap map;
  map.calibration_id = coordinator_.stats().calibration_id + 1;
  map.request_id = request_id;
  map.residual_rms = residual_rms;
  map.stamp_s = dds::wall_now_s();
  map.anchors = anchors;
  coordinator_.stats().calibration_id = map.calibration_id;
  last_map_ = map;
  return map;
}

// A refined map goes out as an ordinary map (request 0, the next calibration_id); while no round
// is in progress, a DONE status of request 0 says what the refinement did.
void CalibratorNode::refine_from_tags(const calibration::TagUpdate& update) {
  if (!refinement_.on_tag_update(update)) return;
  std::vector<calibration::AnchorEstimate> published;
  uint32_t refined_from = 0;
  {
    std::lock_guard<std::mutex> in_order(publish_mutex_);  // not between a round's map and its belief
    locked([&] {
      if (last_map_) published = last_map_->anchors;
      refined_from = last_map_ ? last_map_->calibration_id : 0;
    });
  }
  std::string note;
  const auto refined = refinement_.refine(published, note);
  if (!refined) {
    if (!note.empty()) spdlog::info("{} (not published)", note);
    return;
  }
  bool idle = false;
  std::unique_lock<std::mutex> in_order(publish_mutex_);
  std::optional<StoredMap> map = locked([&]() -> std::optional<StoredMap> {
    // A round's map that came out while this refinement ran is newer: it is not overridden.
    if (last_map_ && last_map_->calibration_id != refined_from) return std::nullopt;
    idle = coordinator_.phase() == Coordinator::Phase::Idle;
    return accept_anchors(*refined, 0, last_map_ ? last_map_->residual_rms : 0.0);
  });
  if (!map) {
    spdlog::info("{} (not published: a newer map came out meanwhile)", note);
    return;
  }
  keep_and_publish(*map);
  in_order.unlock();
  spdlog::info("map {} {}", map->calibration_id, note);
  if (idle) publish_status(0, st::DONE, 1.0f, "map " + std::to_string(map->calibration_id) + " " + note);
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
    f.map = last_map_;
    f.last_failure = last_failure_;
  }
  f.refinement = refinement_.stats();
  return {calibrator_health(f)};
}

void CalibratorNode::publish_map(const StoredMap& map) {
  const msg::AnchorMap message = to_message(map, deployment_.network);
  map_writer_.publish(message);
  viz_.on_map(map, message.header().stamp(), false);  // markers and /tf
}

}  // namespace uwb::calibrator_node
