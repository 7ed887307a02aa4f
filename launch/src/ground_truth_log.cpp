#include "uwb/launch/ground_truth_log.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace uwb::launch {

GroundTruthLog::GroundTruthLog(std::string file) : file_(std::move(file)) {}

bool GroundTruthLog::refresh() {
  std::ifstream in(file_, std::ios::binary);
  if (!in) return false;
  in.seekg(0, std::ios::end);
  const auto size = static_cast<uint64_t>(in.tellg());
  if (size < offset_) {  // rewritten from the start (a new run)
    offset_ = 0;
    partial_.clear();
    header_seen_ = false;
    series_.clear();
    steps_.clear();
  }
  if (size == offset_) return true;
  in.seekg(static_cast<std::streamoff>(offset_));
  std::string chunk(size - offset_, '\0');
  in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
  chunk.resize(static_cast<size_t>(in.gcount()));
  offset_ += chunk.size();
  partial_ += chunk;
  size_t start = 0;
  for (size_t nl; (nl = partial_.find('\n', start)) != std::string::npos; start = nl + 1) {
    std::string line = partial_.substr(start, nl - start);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    parse_line(line);
  }
  partial_.erase(0, start);
  return true;
}

void GroundTruthLog::parse_line(const std::string& line) {
  if (!header_seen_) {
    header_seen_ = true;
    if (line == "time,step,kind,id,x,y,z") return;
    ++malformed_;  // not our format; still try the rows
  }
  if (line.empty()) return;
  std::vector<std::string> f;
  std::stringstream ss(line);
  for (std::string field; std::getline(ss, field, ',');) f.push_back(field);
  if (f.size() != 7 || (f[2] != "anchor" && f[2] != "tag")) {
    ++malformed_;
    return;
  }
  char* end = nullptr;
  TruthSample s;
  bool ok = true;
  auto num = [&](const std::string& t) {
    const double v = std::strtod(t.c_str(), &end);
    ok = ok && end != t.c_str() && *end == '\0';
    return v;
  };
  s.time = num(f[0]);
  const double step = num(f[1]);
  const double id = num(f[3]);
  s.position = {num(f[4]), num(f[5]), num(f[6])};
  if (!ok || step < 0 || id < 0 || id > 65535) {
    ++malformed_;
    return;
  }
  s.step = static_cast<uint64_t>(step);
  const EntityKey key{f[2] == "anchor" ? EntityKind::Anchor : EntityKind::Tag, static_cast<uint16_t>(id)};
  series_[key].push_back(s);
  if (steps_.empty() || steps_.back().second != s.step) steps_.emplace_back(s.time, s.step);
}

std::optional<Eigen::Vector3d> GroundTruthLog::at(EntityKind kind, uint16_t id, double time) const {
  const auto it = series_.find({kind, id});
  if (it == series_.end() || it->second.empty()) return std::nullopt;
  const auto& v = it->second;
  auto after = std::upper_bound(v.begin(), v.end(), time, [](double t, const TruthSample& s) { return t < s.time; });
  if (after == v.begin()) return v.front().position;
  return std::prev(after)->position;
}

}  // namespace uwb::launch
