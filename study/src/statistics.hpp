// Summary statistics of the study's samples.
#pragma once

#include <vector>

namespace uwb::study {

struct Distribution {
  long count = 0;
  double mean = 0.0;
  double p50 = 0.0;
  double p95 = 0.0;
  double rms = 0.0;
};

// NaNs are skipped; all zeros when nothing is left.
Distribution summarize(std::vector<double> values);
// Linear-interpolated quantile of sorted values, q in [0, 1].
double quantile_sorted(const std::vector<double>& sorted, double q);
// sqrt(mean(values)) of squared quantities (NaN skipped); 0 when empty.
double root_mean(const std::vector<double>& squares);

}  // namespace uwb::study
