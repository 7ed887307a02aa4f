// The simulator's ground truth CSV (`time,step,kind,id,x,y,z`, time = Unix time), read while it
// grows: refresh() takes the complete lines appended since the last call.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace uwb::launch {

struct TruthSample {
  double time = 0;
  uint64_t step = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

enum class EntityKind { Anchor, Tag };
using EntityKey = std::pair<EntityKind, uint16_t>;

class GroundTruthLog {
 public:
  explicit GroundTruthLog(std::string file);

  // Reads what was appended; false while the file does not exist. Malformed lines are counted.
  bool refresh();

  // The position at `time`: the row of the last step at or before it (the world moves in steps),
  // the first row before the first step; nullopt for an id never seen.
  std::optional<Eigen::Vector3d> at(EntityKind kind, uint16_t id, double time) const;

  const std::map<EntityKey, std::vector<TruthSample>>& series() const { return series_; }
  // Distinct (time, step) of the rows, in order.
  const std::vector<std::pair<double, uint64_t>>& steps() const { return steps_; }
  uint64_t malformed_lines() const { return malformed_; }
  const std::string& file() const { return file_; }

 private:
  void parse_line(const std::string& line);

  std::string file_;
  uint64_t offset_ = 0;
  std::string partial_;
  bool header_seen_ = false;
  uint64_t malformed_ = 0;
  std::map<EntityKey, std::vector<TruthSample>> series_;
  std::vector<std::pair<double, uint64_t>> steps_;
};

}  // namespace uwb::launch
