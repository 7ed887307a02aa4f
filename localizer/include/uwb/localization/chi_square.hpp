// Chi-square distribution helpers for the residual test (not on the hot path).
#pragma once

namespace uwb::localization {

// P(X > x) for X ~ chi-square with dof degrees of freedom (dof >= 1, x >= 0).
double chi_square_upper_tail(double x, int dof) noexcept;

// The x with P(X > x) = upper_tail_probability, for 0 < p < 1 and dof >= 1; NaN otherwise.
double chi_square_quantile_upper(double upper_tail_probability, int dof) noexcept;

}  // namespace uwb::localization
