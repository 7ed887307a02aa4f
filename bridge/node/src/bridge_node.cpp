#include "uwb/bridge_node/bridge_node.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "uwb/bridge/from_deployment.hpp"
#include "uwb/bridge/pans_shell_session.hpp"
#include "uwb/dds/diagnostics.hpp"
#include "uwb/dds/stamp.hpp"
#include "uwb/dds/topics.hpp"

namespace uwb::bridge_node {

namespace msg = uwb_msgs::msg;
using bridge::Clock;

namespace {
// Budget of one tag-range sample: 100 ranges is about 3 KB, one UDP datagram without fragmentation.
constexpr std::size_t kMaxRangesPerSample = 100;
}  // namespace

BridgeNode::BridgeNode(dds::Participant& participant, const config::Deployment& deployment,
                       const std::vector<std::string>& ports)
    : network_(deployment.network), range_writer_(participant, dds::kRanges),
      diagnostics_writer_(participant, dds::kDiagnostics),
      command_reader_(participant, dds::kCalibrationCommand,
                      [this](const msg::CalibrationCommand& c) { on_command(c); }) {
  // The reader may call back before the loop runs: on_command only posts to the loop.
  std::vector<bridge::DeviceSettings> all = bridge::device_settings(deployment);
  for (const std::string& p : ports) {
    const bool known = std::any_of(all.begin(), all.end(), [&](const auto& s) { return s.port == p; });
    if (!known) throw std::invalid_argument("--device " + p + ": not a port of devices: in " + deployment.file.string());
  }
  for (const auto& s : all) {
    if (!ports.empty() && std::find(ports.begin(), ports.end(), s.port) == ports.end()) continue;
    devices_.push_back(Device{s, bridge::make_runner(s), "", {}, std::nullopt, ""});
    devices_.back().status.port = s.port;
  }
  if (devices_.empty()) throw std::invalid_argument("no devices to bridge (devices: is empty)");
  const uint16_t origin_id = deployment.anchors.front().id;
  for (auto& d : devices_) {
    loop_.add(*d.runner);
    if (d.settings.protocol == bridge::Protocol::TiersAutocal && d.settings.role == bridge::DeviceRole::Anchor &&
        d.settings.id == origin_id)
      origin_ = &d;
    spdlog::info("device {}: {} {} id {}", d.settings.port, bridge::to_string(d.settings.protocol),
                 bridge::to_string(d.settings.role), d.settings.id);
  }
  if (origin_ != nullptr)
    spdlog::info("START commands go to {} (anchor {}, the origin)", origin_->settings.port, origin_id);
  thread_ = std::thread([this] { run(); });
}

BridgeNode::~BridgeNode() {
  stopping_ = true;
  loop_.wake();
  thread_.join();
}

Stats BridgeNode::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

std::vector<std::string> BridgeNode::device_summaries() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> out;
  for (const auto& d : devices_) out.push_back(d.settings.port + ": " + (d.summary.empty() ? "opening" : d.summary));
  return out;
}

void BridgeNode::run() {
  while (!stopping_) {
    loop_.run_once(std::chrono::milliseconds(100));
    for (auto& d : devices_) handle_events(d);
    flush_tag_updates();
    publish_diagnostics_if_due(Clock::now());
  }
}

void BridgeNode::publish_diagnostics_if_due(bridge::TimePoint now) {
  // Once a second, and within 0.2 s of a change (a device unplugged, a START taken).
  if (now < last_diagnostics_ + std::chrono::milliseconds(200)) return;
  if (!diagnostics_due_ && now < last_diagnostics_ + std::chrono::seconds(1)) return;
  diagnostics_due_ = false;
  last_diagnostics_ = now;
  std::vector<dds::Diagnostic> entries;
  for (const Device& d : devices_) {
    bridge::DeviceFacts f;
    f.status = d.status;
    f.origin = &d == origin_;
    if (d.last_range) f.last_range_age_s = std::chrono::duration<double>(now - *d.last_range).count();
    f.last_start = d.last_start;
    bridge::HealthReport r = bridge::device_health(d.settings, f);
    entries.push_back({static_cast<uint8_t>(r.level), std::move(r.name), std::move(r.message),
                       std::move(r.hardware_id), std::move(r.values)});
  }
  if (!diagnostics_writer_.publish(dds::to_diagnostic_array(entries, network_))) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.publish_failures;
  }
}

void BridgeNode::on_command(const msg::CalibrationCommand& c) {
  const uint8_t code = c.command();
  const uint32_t request = c.request_id();
  if (code != msg::CalibrationCommand_Constants::START && code != msg::CalibrationCommand_Constants::ABORT) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++stats_.unknown_commands;
    }
    spdlog::warn("command code {} (request {}) ignored: only START and ABORT exist", code, request);
    return;
  }
  if (origin_ == nullptr) return;  // another bridge owns the origin anchor's device
  loop_.post([this, code, request] {
    if (code == msg::CalibrationCommand_Constants::ABORT) {
      const bool was = origin_->runner->abort_round(Clock::now());
      spdlog::info("request {}: ABORT{}", request, was ? "" : " (no round was running)");
      return;
    }
    start_round(request);
  });
}

// On the loop thread. A START is repeated by a client until the calibrator answers: once is enough.
void BridgeNode::start_round(uint32_t request) {
  diagnostics_due_ = true;
  if (request != 0 && request == last_request_) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.starts_repeated;
    return;
  }
  const uint32_t running = last_request_;
  last_request_ = request;
  const bridge::StartResult r = origin_->runner->start_round(Clock::now());
  const std::string& port = origin_->settings.port;
  std::lock_guard<std::mutex> lock(mutex_);
  if (r == bridge::StartResult::Started) {
    ++stats_.starts;
    origin_->last_start = fmt::format("request {}: written", request);
    spdlog::info("request {}: START written to {}", request, port);
  } else if (r == bridge::StartResult::Held) {
    ++stats_.starts_held;
    origin_->last_start = fmt::format("request {}: held: {} is not connected; START goes out when it is back "
                                      "(within {:g} s)", request, port,
                                      std::chrono::duration<double>(origin_->settings.round_timeout).count());
    spdlog::warn("{}", origin_->last_start);
  } else {  // Busy: the round of the request before is running (or held); its matrix serves both
    ++stats_.starts_refused;
    origin_->last_start = fmt::format("request {}: joins the round of request {}, already running", request, running);
    spdlog::info("request {}: START not written to {}: {}", request, port, bridge::to_string(r));
  }
}

void BridgeNode::handle_events(Device& d) {
  for (bridge::DeviceEvent& e : d.runner->take_events()) {
    if (auto* batch = std::get_if<bridge::RangeBatch>(&e)) {
      if (!batch->ranges.empty()) d.last_range = batch->stamp;
      if (batch->round == 0) add_tag_update(*batch);
      else publish(*batch);
    } else if (auto* failure = std::get_if<bridge::RoundFailure>(&e)) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++stats_.round_failures;
        if (&d == origin_) d.last_start = fmt::format("request {}: failed: {}", last_request_, failure->reason);
      }
      diagnostics_due_ = true;
      spdlog::warn("{}: round failed: {}", d.settings.port, failure->reason);
    } else if (auto* status = std::get_if<bridge::DeviceStatus>(&e)) {
      const std::string line = status->summary();
      {
        std::lock_guard<std::mutex> lock(mutex_);
        d.summary = line;
      }
      d.status = *status;
      diagnostics_due_ = true;
      if (status->state == bridge::DeviceState::Missing || status->state == bridge::DeviceState::Error)
        spdlog::warn("{}: {}", d.settings.port, line);
      else
        spdlog::info("{}: {}", d.settings.port, line);
      if (status->state == bridge::DeviceState::TlvMode && d.settings.protocol == bridge::Protocol::PansShell) {
        // PANS answers shell text in TLV mode: speak TLV to it instead of retrying the shell forever.
        bridge::DeviceSettings tlv = d.settings;
        tlv.protocol = bridge::Protocol::PansTlv;
        d.runner->replace_session(bridge::make_session(tlv), Clock::now());
        std::lock_guard<std::mutex> lock(mutex_);
        ++stats_.tlv_switches;
        spdlog::warn("{}: device is in TLV mode; switched to the TLV API", d.settings.port);
      }
    }
  }
}

void BridgeNode::add_tag_update(const bridge::RangeBatch& batch) {
  if (batch.ranges.empty()) return;
  const uint16_t initiator = batch.ranges.front().initiator;
  // A second update of the same device in this pass goes in the next sample, and so do updates that
  // would take it past 100 ranges (about 3 KB: one datagram, no fragmentation).
  if (std::find(pending_initiators_.begin(), pending_initiators_.end(), initiator) != pending_initiators_.end() ||
      pending_.ranges().size() + batch.ranges.size() > kMaxRangesPerSample)
    flush_tag_updates();
  if (pending_initiators_.empty()) {
    pending_.header(dds::make_header(network_, dds::to_stamp(bridge::wall_clock(batch.stamp))));
    pending_.round(0);
    pending_.ranges().clear();
  }
  pending_initiators_.push_back(initiator);
  append(pending_, batch);
}

void BridgeNode::flush_tag_updates() {
  if (pending_initiators_.empty()) return;
  const bool ok = range_writer_.publish(pending_);
  std::lock_guard<std::mutex> lock(mutex_);
  if (!ok) ++stats_.publish_failures;
  else stats_.tag_updates_published += pending_initiators_.size();
  pending_initiators_.clear();
}

void BridgeNode::publish(const bridge::RangeBatch& batch) {
  msg::RangeArray out;
  out.header(dds::make_header(network_, dds::to_stamp(bridge::wall_clock(batch.stamp))));
  out.round(batch.round);
  append(out, batch);
  const bool ok = range_writer_.publish(out);
  std::lock_guard<std::mutex> lock(mutex_);
  if (!ok) ++stats_.publish_failures;
  else if (batch.round != 0) ++stats_.rounds_published;
  else ++stats_.tag_updates_published;
  if (batch.round != 0)
    spdlog::info("round {} published: {} ranges{}", batch.round, batch.ranges.size(),
                 batch.requested ? "" : " (not requested by this bridge)");
}

void BridgeNode::append(msg::RangeArray& out, const bridge::RangeBatch& batch) {
  const auto stamp = dds::to_stamp(bridge::wall_clock(batch.stamp));
  out.ranges().reserve(out.ranges().size() + batch.ranges.size());
  for (const bridge::Range& r : batch.ranges) {
    msg::Range m;
    m.stamp(stamp);
    m.initiator(r.initiator);
    m.responder(r.responder);
    m.kind(static_cast<uint8_t>(r.kind));
    m.distance(r.distance);
    m.stddev(r.stddev);
    m.samples(r.samples);
    m.quality(r.quality);
    out.ranges().push_back(m);
  }
}

}  // namespace uwb::bridge_node
