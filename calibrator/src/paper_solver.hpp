// The Paper method's least squares: plain (unweighted, non-robust) over every range, Ceres with
// analytic Jacobians, the frame's gauge held by leaving fixed coordinates out of the parameters.
#pragma once

#include "frame_model.hpp"
#include "measurements.hpp"

#include <Eigen/Core>

namespace uwb::calibration::detail {

struct PaperSolveReport {
  int iterations = 0;
  bool usable = false;  // Ceres returned a usable solution
  std::string message;
};

PaperSolveReport solve_paper_ceres(const FrameModel& frame, const std::vector<Measurement>& meas,
                                   int max_iterations, Eigen::VectorXd& q);

}  // namespace uwb::calibration::detail
