// Errors of what the monitor saw against the ground truth, in the map frame (the paper's gauge
// computed from the true anchor positions at the time in question; see gauge_frame.hpp):
// - a map is compared with the truth at the time its round was measured: the START command's
//   stamp (else the MEASURING status', else the map's own stamp less the median START->map
//   latency of the other maps: the monitor misses a START sent before it had joined);
// - a tag fix with the tag's truth at the fix's stamp (the time of its ranges), in the gauge frame
//   of the anchors' truth at that same time.
// Anchor errors cover the anchors the gauge leaves free (all but the origin anchor) unless the
// deployment has fixed anchors, then all. 2-D deployments measure horizontal errors.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "uwb/launch/demo_monitor.hpp"
#include "uwb/launch/gauge_frame.hpp"
#include "uwb/launch/ground_truth_log.hpp"

namespace uwb::launch {

struct AnalysisSetup {
  std::vector<uint16_t> anchor_ids;  // calibration order
  int dimensions = 2;                // calibrator.dimensions (anchors)
  int tag_dimensions = 3;            // localizer.dimensions (tags)
  bool fixed_frame = false;          // fixed anchors: the map frame is the world frame
};

struct AnchorError {
  uint16_t id = 0;
  Eigen::Vector3d estimate = Eigen::Vector3d::Zero(), sigma = Eigen::Vector3d::Zero();
  Eigen::Vector3d truth_map = Eigen::Vector3d::Zero();  // truth in the map frame
  double error = 0;
  bool counted = true;  // false for the gauge's origin anchor
};
struct MapResult {
  SeenMap map;
  double truth_time = 0;
  std::optional<double> start_time;    // the START it answers
  std::optional<double> latency_s;     // START -> AnchorMap
  std::vector<AnchorError> anchors;    // empty when truth is missing
};
struct FixResult {
  SeenFix fix;
  Eigen::Vector3d truth_map = Eigen::Vector3d::Zero();
  Eigen::Vector3d estimate_world = Eigen::Vector3d::Zero();
  double error = 0;
};
struct DriftSample {  // the map in use at a ground-truth step vs the anchors' truth then
  double time = 0;
  uint64_t step = 0;
  uint32_t calibration_id = 0;
  uint16_t anchor = 0;
  double error = 0;
};

struct Stats {
  size_t n = 0;
  double mean = 0, p95 = 0, rms = 0, max = 0;
};
Stats stats_of(std::vector<double> values);

struct CalibrationRow {
  size_t index = 0;  // 1, 2, ...
  uint32_t calibration_id = 0, request_id = 0;
  std::optional<double> start_time, latency_s;
  double map_time = 0;
  Stats anchor_before, anchor_after;  // previous map vs this map, at this round's truth time
  Stats tag_before, tag_after;        // fixes with the previous map / with this map
};

struct Analysis {
  std::vector<MapResult> maps;
  std::vector<FixResult> fixes;
  std::vector<DriftSample> drift;
  std::vector<CalibrationRow> calibrations;
  Stats anchors_all, tags_all;
  double fixes_per_second = 0;
  size_t failed_calibrations = 0;
};

std::optional<GaugeFrame> truth_frame(const AnalysisSetup& setup, const GroundTruthLog& truth, double time);
Analysis analyse(const AnalysisSetup& setup, const GroundTruthLog& truth, const MonitorLog& log);

}  // namespace uwb::launch
