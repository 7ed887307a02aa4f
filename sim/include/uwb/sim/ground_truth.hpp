// Ground truth as CSV, one row per entity per step, for evaluations to compare against:
//   time,step,kind,id,x,y,z
// time in seconds (uwb_sim writes Unix time, so rows line up with DDS stamps), kind "anchor" or
// "tag", id decimal, positions in metres with 4 decimals.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iosfwd>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "uwb/sim/world.hpp"

namespace uwb::sim {

struct GroundTruthRow {
  double time = 0.0;
  uint64_t step = 0;
  EntityKind kind = EntityKind::Anchor;
  uint16_t id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

void write_ground_truth_header(std::ostream& out);
// Every anchor, then every tag, at the world's current step.
void write_ground_truth_rows(std::ostream& out, const World& world, double time);

class GroundTruthWriter {
 public:
  // Creates the parent folder; throws std::runtime_error when the file cannot be written.
  explicit GroundTruthWriter(const std::filesystem::path& file);
  void write(const World& world, double time);  // rows are flushed, so a killed run keeps them
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
  std::ofstream out_;
};

// Reads a file written above; throws std::runtime_error naming the line on bad input.
std::vector<GroundTruthRow> read_ground_truth(const std::filesystem::path& file);

}  // namespace uwb::sim
