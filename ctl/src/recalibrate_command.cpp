// uwb_ctl recalibrate BAG --config FILE: the rounds of a bag through uwb::calibration with the
// deployment's settings, as the calibrator solves them, without DDS: the offline tuning loop.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>

#include "commands.hpp"
#include "message_format.hpp"
#include "uwb/bag/bag_error.hpp"
#include "uwb/bag/bag_reader.hpp"
#include "uwb/calibration/calibrator.hpp"
#include "uwb/calibrator_node/calibrator_node.hpp"
#include "uwb/calibrator_node/map_message.hpp"
#include "uwb/calibrator_node/round_pairs.hpp"
#include "uwb/config/deployment.hpp"
#include "uwb/dds/cdr.hpp"
#include "uwb/dds/stamp.hpp"

namespace uwb::ctl {
namespace {
namespace msg = uwb_msgs::msg;

constexpr const char* kRangeArray = "uwb_msgs/msg/RangeArray";

// The calibrator's part that turns rounds into maps: each map seeds the next solve.
class Replay {
 public:
  explicit Replay(const config::Deployment& d)
      : network_(d.network), specs_(calibrator_node::anchor_specs(d)), solver_(calibrator_node::calibration_options(d)) {}

  // One message of the ranges topic at `t_s` seconds into the bag; prints what it gave.
  void take(const msg::RangeArray& round, double t_s) {
    if (round.round() == 0) return;  // streamed tag ranges
    const std::vector<calibration::PairRange> pairs = calibrator_node::round_pairs(round);
    if (pairs.empty()) return;
    ++rounds_;
    const std::string head = fmt::format("round {} (+{:.3f} s, {} ranges): ", round.round(), t_s, pairs.size());
    // As the calibrator: a round not stamped after the last one taken is out of order or repeated.
    const double stamp_s = dds::to_seconds(round.header().stamp());
    if (stamp_s > 0.0 && stamp_s <= last_stamp_s_) {
      ++stale_;
      std::printf("%sdropped: stamped %.3f, not after the last round taken\n", head.c_str(), stamp_s);
      return;
    }
    if (stamp_s > 0.0) last_stamp_s_ = stamp_s;
    const calibration::Result result = solver_.calibrate(specs_, pairs, previous_.empty() ? nullptr : &previous_);
    if (!result.ok) {
      ++failed_;
      std::printf("%snot solved: %s\n", head.c_str(), result.reason.c_str());
      return;
    }
    print_map(head, result);
  }

  int rounds() const { return rounds_; }
  int maps() const { return static_cast<int>(residuals_.size()); }

  std::string summary(const std::string& bag) const {
    std::string line = fmt::format("{}: {} rounds, {} maps, {} not solved, {} dropped", bag, rounds_, maps(), failed_, stale_);
    if (!residuals_.empty()) {
      double sum = 0;
      for (double r : residuals_) sum += r;
      line += fmt::format("; residual rms mean {:.4f} m, max {:.4f} m", sum / static_cast<double>(residuals_.size()),
                          *std::max_element(residuals_.begin(), residuals_.end()));
    }
    return line;
  }

 private:
  void print_map(const std::string& head, const calibration::Result& result) {
    calibrator_node::StoredMap map;
    map.calibration_id = static_cast<uint32_t>(residuals_.size() + 1);
    map.residual_rms = result.residual_rms_m;
    map.anchors = result.anchors;
    std::printf("%s%s", head.c_str(), format_map_table(calibrator_node::to_message(map, network_)).c_str());
    for (const std::string& note : result.notes) std::printf("  note: %s\n", note.c_str());
    residuals_.push_back(result.residual_rms_m);
    previous_ = result.positions();
  }

  const std::string network_;
  const std::vector<calibration::AnchorSpec> specs_;
  calibration::Calibrator solver_;
  std::vector<calibration::AnchorPosition> previous_;
  double last_stamp_s_ = 0.0;
  int rounds_ = 0, failed_ = 0, stale_ = 0;
  std::vector<double> residuals_;
};

std::size_t ranges_topic(const bag::BagReader& reader, const std::string& name) {
  const auto topic = reader.find_topic(name);
  if (!topic) throw bag::BagError(reader.name() + ": no topic " + name + " (--topic names the rounds' topic)");
  const bag::TopicMetadata& t = reader.topics()[*topic];
  if (t.type != kRangeArray || t.serialization_format != "cdr")
    throw bag::BagError(reader.name() + ": topic " + name + " has type " + t.type + " (" + t.serialization_format +
                        "); rounds are " + kRangeArray + " (cdr)");
  return *topic;
}

}  // namespace

int run_recalibrate(CtlOptions& options, const RecalibrateOptions& r) {
  if (options.config.empty())
    throw UsageError("recalibrate: --config FILE is needed (the deployment's anchors and calibrator settings)");
  const config::Deployment deployment = config::load_deployment(options.config);
  bag::BagReader reader(r.bag);
  const std::size_t topic = ranges_topic(reader, r.topic);
  reader.check_counts();
  reader.select({topic});
  Replay replay(deployment);
  bag::BagMessage m;
  msg::RangeArray round;
  for (uint64_t n = 1; reader.next(m); ++n) {
    if (!dds::from_cdr<msg::RangeArrayPubSubType>(m.data, round))
      throw bag::BagError(reader.name() + ": topic " + r.topic + ": message " + std::to_string(n) +
                          " is not a whole " + kRangeArray + ": the bag is truncated or damaged");
    replay.take(round, static_cast<double>(m.timestamp_ns - reader.metadata().starting_time_ns) * 1e-9);
  }
  std::printf("%s\n", replay.summary(reader.name()).c_str());
  if (replay.rounds() == 0) std::fprintf(stderr, "uwb_ctl: recalibrate: no calibration rounds on %s\n", r.topic.c_str());
  return replay.maps() > 0 ? 0 : 1;
}

}  // namespace uwb::ctl
