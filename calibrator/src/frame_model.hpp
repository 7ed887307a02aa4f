// The map frame as a parameterisation: every anchor's position is origin + basis * q, where q are
// that anchor's free coordinates (0..3). Gauge-fixed and fixed coordinates are not in q.
#pragma once

#include "uwb/calibration/types.hpp"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace uwb::calibration::detail {

struct AnchorParam {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Matrix3d basis = Eigen::Matrix3d::Zero();  // first nfree columns are used (orthonormal)
  int nfree = 0;
  int offset = 0;  // into q
};

// A discrete symmetry the parameterisation leaves open: when the subjects' centroid is on the
// negative side of the line/plane (point, normal), every position p becomes
// point + transform * (p - point).
struct Normalization {
  std::vector<int> subjects;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  Eigen::Matrix3d transform = Eigen::Matrix3d::Identity();
  bool is_reflection = false;  // a mirror image (the previous map may decide it instead)
};

enum class FrameKind {
  Gauge,         // no fixed anchors: the paper's gauge
  OneFixed,      // the paper's gauge of [fixed, others...] translated to the fixed anchor
  TwoFixedAxis,  // 3-D, fixed anchors on one line: gauge turned onto that line
  Mirror,        // fixed anchors pin all but a mirror image
  Pinned,        // fixed anchors pin everything
};

struct FrameModel {
  int dims = 2;
  FrameKind kind = FrameKind::Gauge;
  std::vector<AnchorParam> params;
  int nfree = 0;
  std::vector<int> order;  // gauge order: fixed anchors first (anchors order), then the others
  std::vector<int> fixed;  // indices of fixed anchors
  std::vector<Normalization> normalizations;  // rotations first, the reflection (if any) last
  Eigen::Vector3d pin_point = Eigen::Vector3d::Zero();        // OneFixed / TwoFixedAxis
  Eigen::Matrix3d pin_rotation = Eigen::Matrix3d::Identity(); // TwoFixedAxis

  Eigen::Vector3d position(int i, const Eigen::VectorXd& q) const {
    const AnchorParam& a = params[static_cast<std::size_t>(i)];
    if (a.nfree == 0) return a.origin;
    return a.origin + a.basis.leftCols(a.nfree) * q.segment(a.offset, a.nfree);
  }
};

// z of an anchor in a planar solve.
double planar_height(const AnchorSpec& spec);

// Builds the model; false with a reason on bad fixed anchors.
bool build_frame(const std::vector<AnchorSpec>& anchors, int dims, FrameModel& frame,
                 std::string& reason);

// Moves an arbitrary configuration (e.g. from MDS) rigidly into the map frame and applies the
// normalizations; in 2-D z becomes each anchor's planar height. `previous` (same size, may have
// gaps) decides the reflection when it has anchors in common.
void align_to_frame(const FrameModel& frame, const std::vector<AnchorSpec>& anchors,
                    std::vector<Eigen::Vector3d>& config,
                    const std::vector<std::optional<Eigen::Vector3d>>* previous);

// Applies the normalizations only. Returns true when a reflection was chosen by `previous`.
bool normalize(const FrameModel& frame, std::vector<Eigen::Vector3d>& positions,
               const std::vector<std::optional<Eigen::Vector3d>>* previous);

// Least-squares free coordinates of positions (exact when they satisfy the frame).
void project(const FrameModel& frame, const std::vector<Eigen::Vector3d>& positions,
             Eigen::VectorXd& q);

void positions_of(const FrameModel& frame, const Eigen::VectorXd& q,
                  std::vector<Eigen::Vector3d>& positions);

}  // namespace uwb::calibration::detail
