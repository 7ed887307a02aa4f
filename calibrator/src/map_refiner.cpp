#include "uwb/calibration/map_refiner.hpp"

#include "map_adjustment.hpp"
#include "map_belief.hpp"

#include "uwb/calibration/map_trial.hpp"

#include "uwb/localization/localizer.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <utility>

namespace uwb::calibration {

using namespace detail;

const char* validate_refiner_options(const RefinerOptions& o) noexcept {
  if (o.dimensions != 2 && o.dimensions != 3) return "dimensions must be 2 or 3";
  if (o.tag_dimensions != 2 && o.tag_dimensions != 3) return "tag_dimensions must be 2 or 3";
  if (!std::isfinite(o.tag_height_m)) return "tag_height_m must be finite";
  if (!(o.tag_height_sigma_m >= 0.0)) return "tag_height_sigma_m must be >= 0";
  if (!(o.systematic_sigma_m >= 0.0) || !(o.default_stddev_m > 0.0)) return "range sigmas must be positive";
  if (!(o.systematic_sigma_m + o.default_stddev_m > 0.0)) return "a range needs a positive sigma";
  if (!(o.unknown_offset_sigma_m > 0.0) || !(o.common_offset_sigma_m > 0.0)) return "offset priors must be positive";
  if (!(o.segment_length_m >= 0.0)) return "segment_length_m must be >= 0";
  if (!(o.loss_scale > 0.0)) return "loss_scale must be positive";
  if (!(o.position_walk_m_per_sqrt_s >= 0.0) || !(o.offset_walk_m_per_sqrt_s >= 0.0)) return "random walks must be >= 0";
  if (o.max_updates < o.min_updates || o.max_updates == 0) return "max_updates must be >= min_updates and > 0";
  if (o.max_iterations < 1) return "max_iterations must be >= 1";
  return nullptr;
}

namespace {

constexpr double kTagOffsetPriorSigmaM = 1.0;  // a tag's own offset: found from its ranges

}  // namespace

struct MapRefiner::Impl {
  RefinerOptions options;
  localization::Localizer localizer;
  std::optional<MapBelief> belief;
  std::vector<WindowUpdate> updates;
  std::vector<WindowPair> pairs;
  std::map<std::uint16_t, Eigen::Vector3d> last_counted;  // per tag: where its last counted update was
  std::map<std::uint16_t, double> tag_offset;             // per tag: its offset at its last fix
  const char* invalid = nullptr;                          // validate_refiner_options(options)

  explicit Impl(const RefinerOptions& o) : options(o), localizer(tag_fix_options(o)), invalid(validate_refiner_options(o)) {}

  double range_sigma(double stddev) const {
    const double s = stddev > 0.0 ? stddev : options.default_stddev_m;
    return std::sqrt(s * s + options.systematic_sigma_m * options.systematic_sigma_m);
  }

  // The update's ranges to anchors of the map, as the localizer takes them, and their indices.
  void as_fix_input(const TagUpdate& u, std::vector<localization::AnchorRange>& in, std::vector<int>& index) const {
    const localization::Options& lo = localizer.options();
    for (const TagRange& r : u.ranges) {
      const int i = belief->anchor_of(r.anchor);
      if (i < 0 || !localization::usable_distance(r.distance_m, lo)) continue;
      if (std::find(index.begin(), index.end(), i) != index.end()) continue;  // one range per anchor
      localization::AnchorRange a;
      a.anchor_id = r.anchor;
      a.anchor_position = belief->anchors[static_cast<std::size_t>(i)].position;
      a.distance_m = r.distance_m;
      a.stddev_m = r.stddev_m;
      a.range_offset_m = belief->offset(i);
      in.push_back(a);
      index.push_back(i);
    }
  }

  WindowUpdate counted(const TagUpdate& u, const std::vector<localization::AnchorRange>& in,
                       const std::vector<int>& index, const localization::Fix& fix) const {
    WindowUpdate w;
    w.tag = u.tag;
    w.stamp_s = u.stamp_s;
    w.start = fix.position;
    w.offset_start_m = fix.offset_m;
    for (std::size_t k = 0; k < in.size(); ++k) {
      const bool rejected = std::find(fix.rejected_indices.begin(), fix.rejected_indices.begin() + fix.rejected_count,
                                      k) != fix.rejected_indices.begin() + fix.rejected_count;
      if (!rejected) w.ranges.push_back({index[k], in[k].distance_m, range_sigma(in[k].stddev_m)});
    }
    return w;
  }
};

MapRefiner::MapRefiner(RefinerOptions options) : impl_(std::make_unique<Impl>(options)) {}
MapRefiner::~MapRefiner() = default;
MapRefiner::MapRefiner(MapRefiner&&) noexcept = default;
MapRefiner& MapRefiner::operator=(MapRefiner&&) noexcept = default;

const RefinerOptions& MapRefiner::options() const { return impl_->options; }
bool MapRefiner::has_map() const { return impl_->belief.has_value(); }
std::size_t MapRefiner::pending_updates() const { return impl_->updates.size(); }
std::size_t MapRefiner::pending_pairs() const { return impl_->pairs.size(); }

void MapRefiner::reset(const std::vector<AnchorEstimate>& map, double stamp_s, const Eigen::MatrixXd* joint,
                       const std::vector<std::uint16_t>& moving) {
  impl_->belief = make_belief(map, stamp_s, joint, moving, impl_->options);
  impl_->updates.clear();
  impl_->pairs.clear();
}

bool MapRefiner::add(const TagUpdate& update) {
  Impl& m = *impl_;
  if (!m.belief || m.invalid) return false;
  std::vector<localization::AnchorRange> in;
  std::vector<int> index;
  m.as_fix_input(update, in, index);
  if (in.size() < 3) return false;
  const auto known = m.tag_offset.find(update.tag);
  const localization::OffsetPrior prior{known == m.tag_offset.end() ? 0.0 : known->second,
                                        kTagOffsetPriorSigmaM * kTagOffsetPriorSigmaM};
  const localization::Fix fix = m.localizer.solve(in, prior);
  if (!fix.ok || fix.anchors_used < m.options.tag_dimensions + 1) return false;
  m.tag_offset[update.tag] = fix.offset_m;
  const auto last = m.last_counted.find(update.tag);
  if (last != m.last_counted.end() && (fix.position - last->second).norm() < m.options.segment_length_m) return false;
  m.last_counted[update.tag] = fix.position;
  m.updates.push_back(m.counted(update, in, index, fix));
  if (m.updates.size() > m.options.max_updates) m.updates.erase(m.updates.begin());
  return true;
}

// i->j and j->i of one pair share its systematic error: they enter as one range, their mean.
void MapRefiner::add_pairs(const std::vector<PairRange>& ranges) {
  Impl& m = *impl_;
  if (!m.belief) return;
  std::map<std::pair<int, int>, std::pair<double, double>> sums;  // (i, j) -> (sum of d, sum of SDs)
  std::map<std::pair<int, int>, int> counts;
  for (const PairRange& r : ranges) {
    const int i = m.belief->anchor_of(r.from), j = m.belief->anchor_of(r.to);
    if (i < 0 || j < 0 || i == j || !(r.distance_m > 0.0) || !std::isfinite(r.distance_m)) continue;
    const double sd = r.stddev_m > 0.0 ? r.stddev_m / std::sqrt(std::max<double>(r.samples, 1)) : m.options.default_stddev_m;
    auto& s = sums[{std::min(i, j), std::max(i, j)}];
    s.first += r.distance_m;
    s.second += sd;
    ++counts[{std::min(i, j), std::max(i, j)}];
  }
  for (const auto& [key, s] : sums) {
    const int n = counts[key];
    const double sd = s.second / n;
    m.pairs.push_back({key.first, key.second, s.first / n,
                       std::sqrt(sd * sd + m.options.systematic_sigma_m * m.options.systematic_sigma_m)});
  }
}

Refinement MapRefiner::refine(double stamp_s) {
  Impl& m = *impl_;
  Refinement out;
  if (m.invalid) {
    out.reason = std::string("invalid refiner options: ") + m.invalid;
    return out;
  }
  if (!m.belief) {
    out.reason = "no map to refine";
    return out;
  }
  if (m.updates.size() < m.options.min_updates && m.pairs.empty()) {
    out.reason = std::to_string(m.updates.size()) + " tag updates counted, " + std::to_string(m.options.min_updates) +
                 " needed";
    return out;
  }
  MapBelief trial = *m.belief;
  diffuse(trial, stamp_s, m.options);
  const AdjustmentReport report = adjust(trial, m.updates, m.pairs, m.options);
  out.updates = m.updates.size();
  out.pairs = m.pairs.size();
  out.ok = report.ok;
  out.reason = report.reason;
  out.discounted = report.discounted;
  out.residual_rms_m = report.residual_rms_m;
  if (!report.ok) return out;
  m.updates.clear();
  m.pairs.clear();
  m.belief = std::move(trial);
  out.anchors = to_map(*m.belief);
  return out;
}

std::vector<AnchorEstimate> MapRefiner::map() const {
  return impl_->belief ? to_map(*impl_->belief) : std::vector<AnchorEstimate>{};
}

Eigen::MatrixXd MapRefiner::joint_covariance() const {
  return impl_->belief ? detail::joint_covariance(*impl_->belief) : Eigen::MatrixXd{};
}

std::vector<CarriedOffset> MapRefiner::carried_offsets() const {
  return impl_->belief ? offsets_of(*impl_->belief) : std::vector<CarriedOffset>{};
}

std::vector<CarriedOffset> MapRefiner::carried_offsets_at(double stamp_s) const {
  if (!impl_->belief) return {};
  MapBelief b = *impl_->belief;
  if (std::isfinite(stamp_s)) diffuse(b, stamp_s, impl_->options);
  return offsets_of(b);
}

bool MapRefiner::moved_beyond_sigma(const std::vector<AnchorEstimate>& published) const {
  if (!impl_->belief) return false;
  const MapBelief& b = *impl_->belief;
  if (published.size() != b.anchors.size()) return true;
  const Eigen::LLT<Eigen::MatrixXd> llt(b.cov + 1e-12 * Eigen::MatrixXd::Identity(b.size(), b.size()));
  const Eigen::MatrixXd info = llt.solve(Eigen::MatrixXd::Identity(b.size(), b.size()));
  for (std::size_t i = 0; i < b.anchors.size(); ++i) {
    double m = 0.0;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        const int ir = b.layout.at(i, r), ic = b.layout.at(i, c);
        if (ir >= 0 && ic >= 0)
          m += (b.anchors[i].position(r) - published[i].position(r)) * info(ir, ic) *
               (b.anchors[i].position(c) - published[i].position(c));
      }
    const double dv = b.offset(static_cast<Eigen::Index>(i)) - published[i].range_offset;
    const int k = b.layout.offset(i);
    if (m >= 1.0 || dv * dv * info(k, k) >= 1.0) return true;
  }
  return false;
}

}  // namespace uwb::calibration
