#include "real_data.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace uwb::real_data {
namespace {

// Calls row(stream) for every non-empty line of folder/name; row returns false on a bad line.
template <class Row>
void for_each_line(const std::string& folder, const std::string& name, Row row) {
  const std::string path = folder + "/" + name;
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream fields(line);
    if (!row(fields)) throw std::runtime_error(path + ":" + std::to_string(number) + ": malformed");
  }
}

TagUpdate& update_for(std::map<long, TagUpdate>& by_seq, long seq, int tag) {
  TagUpdate& u = by_seq[seq];
  u.seq = seq;
  u.tag = static_cast<std::uint16_t>(tag);
  return u;
}

}  // namespace

Run load_run(const std::string& folder) {
  Run run;
  for_each_line(folder, "map.txt", [&](std::istringstream& f) {
    int id = 0;
    Eigen::Vector3d p;
    if (!(f >> id >> p.x() >> p.y() >> p.z())) return false;
    run.anchors[static_cast<std::uint16_t>(id)] = p;
    return true;
  });
  std::map<long, TagUpdate> by_seq;
  for_each_line(folder, "tags.txt", [&](std::istringstream& f) {
    long seq = 0;
    int tag = 0, anchor = 0;
    localization::AnchorRange r;
    if (!(f >> seq >> tag >> anchor >> r.distance_m >> r.stddev_m)) return false;
    const auto it = run.anchors.find(static_cast<std::uint16_t>(anchor));
    if (it == run.anchors.end()) return false;
    r.anchor_id = it->first;
    r.anchor_position = it->second;
    update_for(by_seq, seq, tag).ranges.push_back(r);
    return true;
  });
  for_each_line(folder, "tags_truth.txt", [&](std::istringstream& f) {
    long seq = 0;
    int tag = 0;
    Eigen::Vector3d p;
    if (!(f >> seq >> tag >> p.x() >> p.y() >> p.z())) return false;
    update_for(by_seq, seq, tag).truth = p;
    return true;
  });
  for_each_line(folder, "epochs.txt", [&](std::istringstream& f) {
    long seq = 0;
    int tag = 0;
    double t = 0.0;
    if (!(f >> seq >> tag >> t)) return false;
    update_for(by_seq, seq, tag).stamp_s = t;
    return true;
  });
  for (auto& [seq, u] : by_seq) run.updates.push_back(std::move(u));
  return run;
}

}  // namespace uwb::real_data
