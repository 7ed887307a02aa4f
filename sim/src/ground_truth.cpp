#include "uwb/sim/ground_truth.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace uwb::sim {

void write_ground_truth_header(std::ostream& out) { out << "time,step,kind,id,x,y,z\n"; }

namespace {
void write_row(std::ostream& out, double time, uint64_t step, EntityKind kind, uint16_t id,
               const Eigen::Vector3d& p) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%.6f,%llu,%s,%u,%.4f,%.4f,%.4f\n", time,
                static_cast<unsigned long long>(step), to_string(kind), static_cast<unsigned>(id),
                p.x(), p.y(), p.z());
  out << buf;
}
}  // namespace

void write_ground_truth_rows(std::ostream& out, const World& world, double time) {
  for (std::size_t i = 0; i < world.anchor_count(); ++i) {
    write_row(out, time, world.step_count(), EntityKind::Anchor, world.anchor_id(i),
              world.anchor_position(i));
  }
  for (std::size_t i = 0; i < world.tag_count(); ++i) {
    write_row(out, time, world.step_count(), EntityKind::Tag, world.tag_id(i), world.tag_position(i));
  }
}

GroundTruthWriter::GroundTruthWriter(const std::filesystem::path& file) : file_(file) {
  std::error_code ec;
  if (file_.has_parent_path()) std::filesystem::create_directories(file_.parent_path(), ec);
  out_.open(file_, std::ios::out | std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write ground truth file " + file_.string());
  write_ground_truth_header(out_);
  out_.flush();
}

void GroundTruthWriter::write(const World& world, double time) {
  write_ground_truth_rows(out_, world, time);
  out_.flush();
  if (!out_) throw std::runtime_error("write to ground truth file " + file_.string() + " failed");
}

std::vector<GroundTruthRow> read_ground_truth(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read ground truth file " + file.string());
  std::vector<GroundTruthRow> rows;
  std::string line;
  std::size_t line_no = 0;
  auto bad = [&](const std::string& why) {
    return std::runtime_error(file.string() + ":" + std::to_string(line_no) + ": " + why);
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no == 1) {
      if (line != "time,step,kind,id,x,y,z") throw bad("not a ground truth header");
      continue;
    }
    if (line.empty()) continue;
    std::istringstream fields(line);
    std::string f[7];
    for (std::string& s : f) {
      if (!std::getline(fields, s, ',')) throw bad("expected 7 fields");
    }
    GroundTruthRow r;
    try {
      r.time = std::stod(f[0]);
      r.step = std::stoull(f[1]);
      if (f[2] == "anchor") r.kind = EntityKind::Anchor;
      else if (f[2] == "tag") r.kind = EntityKind::Tag;
      else throw bad("kind must be anchor or tag");
      const unsigned long id = std::stoul(f[3]);
      if (id > 0xFFFF) throw bad("id out of range");
      r.id = static_cast<uint16_t>(id);
      r.position = Eigen::Vector3d(std::stod(f[4]), std::stod(f[5]), std::stod(f[6]));
    } catch (const std::logic_error&) {
      throw bad("bad number");
    }
    rows.push_back(r);
  }
  return rows;
}

}  // namespace uwb::sim
