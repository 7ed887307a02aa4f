#include "measurements.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace uwb::calibration::detail {

bool clean_ranges(const std::vector<AnchorSpec>& anchors, const std::vector<PairRange>& ranges,
                  double max_range_m, MeasurementSet& out, std::string& reason) {
  out.list.clear();
  out.counts = InputCounts{};
  out.any_stddev_known = false;
  std::unordered_map<std::uint16_t, int> index;
  index.reserve(anchors.size() * 2);
  for (std::size_t k = 0; k < anchors.size(); ++k) {
    if (!index.emplace(anchors[k].id, static_cast<int>(k)).second) {
      reason = "anchor id " + std::to_string(anchors[k].id) + " appears twice in the anchor list";
      return false;
    }
  }
  out.counts.received = ranges.size();
  out.list.reserve(ranges.size());
  for (const PairRange& r : ranges) {
    const auto a = index.find(r.from);
    const auto b = index.find(r.to);
    if (a == index.end() || b == index.end()) {
      ++out.counts.dropped_unknown_id;
      continue;
    }
    if (a->second == b->second) {
      ++out.counts.dropped_self;
      continue;
    }
    if (!std::isfinite(r.distance_m) || r.distance_m <= 0.0 || r.distance_m > max_range_m) {
      ++out.counts.dropped_invalid;
      continue;
    }
    Measurement m;
    m.i = a->second;
    m.j = b->second;
    m.d = r.distance_m;
    m.samples = static_cast<int>(std::max<std::uint32_t>(r.samples, 1u));
    if (std::isfinite(r.stddev_m) && r.stddev_m >= 0.0) {
      m.stddev = r.stddev_m;
    } else {
      ++out.counts.stddev_ignored;
      m.stddev = 0.0;
    }
    if (m.stddev > 0.0) out.any_stddev_known = true;
    out.list.push_back(m);
  }
  out.counts.used = out.list.size();
  return true;
}

void assign_robust_sigmas(MeasurementSet& set, const Options& options) {
  // Median reported variance of the round: the prior each pair's SD is shrunk toward.
  std::vector<double> var;
  var.reserve(set.list.size());
  for (const auto& m : set.list)
    if (m.stddev > 0.0) var.push_back(m.stddev * m.stddev);
  // The median of s^2 / sigma^2 ~ chi2_k / k is below 1 (k = samples - 1): undo that.
  double prior_var = 0.0;
  double typical_k = 1.0;
  if (!var.empty()) {
    auto mid = var.begin() + static_cast<std::ptrdiff_t>(var.size() / 2);
    std::nth_element(var.begin(), mid, var.end());
    std::vector<int> ks;
    for (const auto& m : set.list)
      if (m.stddev > 0.0) ks.push_back(std::max(m.samples - 1, 1));
    std::nth_element(ks.begin(), ks.begin() + static_cast<std::ptrdiff_t>(ks.size() / 2), ks.end());
    typical_k = ks[ks.size() / 2];
    const double median_ratio = std::pow(1.0 - 2.0 / (9.0 * typical_k), 3);  // Wilson-Hilferty
    prior_var = *mid / median_ratio;
  }
  const double nu = std::max(options.sigma_prior_dof, 0.0);
  const double floor = std::max(options.min_sigma_m, 1e-6);
  for (auto& m : set.list) {
    const double n = static_cast<double>(m.samples);
    double sample_var;
    if (m.stddev > 0.0) {
      if (m.samples > 1) {
        sample_var = (nu * prior_var + (n - 1.0) * m.stddev * m.stddev) / (nu + n - 1.0);
      } else {
        sample_var = m.stddev * m.stddev;
      }
    } else {
      sample_var = options.default_sigma_m * options.default_sigma_m;
    }
    const double statistical = std::max(std::sqrt(sample_var / n), floor);
    m.sigma = std::sqrt(statistical * statistical + options.systematic_sigma_m * options.systematic_sigma_m);
  }
}

void assign_unit_sigmas(MeasurementSet& set) {
  for (auto& m : set.list) m.sigma = 1.0;
}

}  // namespace uwb::calibration::detail
