#include "frame_model.hpp"

#include <Eigen/Dense>

#include <cmath>

namespace uwb::calibration::detail {
namespace {

const Eigen::Vector3d kX = Eigen::Vector3d::UnitX();
const Eigen::Vector3d kY = Eigen::Vector3d::UnitY();
const Eigen::Vector3d kZ = Eigen::Vector3d::UnitZ();

Eigen::Vector3d flat(const Eigen::Vector3d& v) { return {v.x(), v.y(), 0.0}; }

// The smallest rotation taking +x to the unit vector u (180 degrees about z when u = -x).
Eigen::Matrix3d min_rotation_from_x(const Eigen::Vector3d& u) {
  const Eigen::Vector3d v = kX.cross(u);
  const double c = kX.dot(u);
  if (c < -1.0 + 1e-12) return Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal();
  Eigen::Matrix3d vx;
  vx << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return Eigen::Matrix3d::Identity() + vx + vx * vx / (1.0 + c);
}

Eigen::Matrix3d reflection(const Eigen::Vector3d& n) {
  return Eigen::Matrix3d::Identity() - 2.0 * n * n.transpose();
}

Eigen::Matrix3d half_turn(const Eigen::Vector3d& axis) {
  return 2.0 * axis * axis.transpose() - Eigen::Matrix3d::Identity();
}

void set_free(AnchorParam& a, const Eigen::Vector3d& origin, std::initializer_list<Eigen::Vector3d> cols) {
  a.origin = origin;
  a.nfree = 0;
  for (const auto& c : cols) a.basis.col(a.nfree++) = c;
}

// Affine rank of points (dims used), with a tolerance in metres.
int affine_rank(const std::vector<Eigen::Vector3d>& pts, int dims) {
  if (pts.size() < 2) return 0;
  Eigen::MatrixXd m(static_cast<Eigen::Index>(pts.size() - 1), dims);
  for (std::size_t k = 1; k < pts.size(); ++k)
    m.row(static_cast<Eigen::Index>(k - 1)) = (pts[k] - pts[0]).head(dims).transpose();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(m);
  int r = 0;
  for (Eigen::Index k = 0; k < svd.singularValues().size(); ++k)
    if (svd.singularValues()(k) > 1e-6) ++r;
  return r;
}

Eigen::Vector3d apply(const Normalization& n, const Eigen::Vector3d& p) {
  return n.point + n.transform * (p - n.point);
}

}  // namespace

double planar_height(const AnchorSpec& spec) {
  if (spec.fixed && spec.position) return spec.position->z();
  if (spec.height) return *spec.height;
  if (spec.position) return spec.position->z();
  return 0.0;
}

namespace {

// Fixed anchors (validated) and the others, in anchors order; fixed positions flattened in 2-D.
bool split_fixed(const std::vector<AnchorSpec>& anchors, int dims, FrameModel& frame, std::vector<int>& others,
                 std::vector<Eigen::Vector3d>& fixed_pos, std::string& reason) {
  for (int i = 0; i < static_cast<int>(anchors.size()); ++i) {
    const AnchorSpec& a = anchors[static_cast<std::size_t>(i)];
    if (!a.fixed) {
      others.push_back(i);
      continue;
    }
    if (!a.position) {
      reason = "anchor " + std::to_string(a.id) + " is fixed but has no position";
      return false;
    }
    if (!a.position->allFinite()) {
      reason = "anchor " + std::to_string(a.id) + " is fixed at a non-finite position";
      return false;
    }
    frame.fixed.push_back(i);
    fixed_pos.push_back(dims == 2 ? flat(*a.position) : *a.position);
  }
  return true;
}

// No fixed anchor: the paper's gauge at the origin; one: the same gauge at the fixed anchor.
void gauge_params(const std::vector<AnchorSpec>& anchors, FrameModel& frame) {
  const int dims = frame.dims;
  auto z_of = [&](int i) { return dims == 2 ? planar_height(anchors[static_cast<std::size_t>(i)]) : 0.0; };
  auto param = [&](int i) -> AnchorParam& { return frame.params[static_cast<std::size_t>(i)]; };
  const std::vector<int>& s = frame.order;
  auto ssize = [&](std::size_t k) { return s.size() > k; };
  const Eigen::Vector3d o =
      frame.kind == FrameKind::Gauge ? Eigen::Vector3d::Zero() : *anchors[static_cast<std::size_t>(s[0])].position;
  frame.pin_point = o;
  const Eigen::Vector3d o2(o.x(), o.y(), 0.0);
  if (frame.kind == FrameKind::Gauge) param(s[0]).origin = dims == 2 ? Eigen::Vector3d(0, 0, z_of(s[0])) : o;
  param(s[0]).nfree = 0;
  if (dims == 2) {
    if (ssize(1)) set_free(param(s[1]), o2 + Eigen::Vector3d(0, 0, z_of(s[1])), {kX});
    if (ssize(1)) frame.normalizations.push_back({{s[1]}, o2, kX, half_turn(kZ), false});
    if (ssize(2)) frame.normalizations.push_back({{s[2]}, o2, kY, reflection(kY), true});
  } else {
    if (ssize(1)) set_free(param(s[1]), o, {kX});
    if (ssize(2)) set_free(param(s[2]), o, {kX, kY});
    if (ssize(1)) frame.normalizations.push_back({{s[1]}, o, kX, half_turn(kZ), false});
    if (ssize(2)) frame.normalizations.push_back({{s[2]}, o, kY, half_turn(kX), false});
    if (ssize(3)) frame.normalizations.push_back({{s[3]}, o, kZ, reflection(kZ), true});
  }
}

// 3-D, fixed anchors on one line: the gauge turned onto that line.
void two_fixed_axis_params(const std::vector<int>& others, const std::vector<Eigen::Vector3d>& fixed_pos,
                           FrameModel& frame) {
  const Eigen::Vector3d p0 = fixed_pos[0];
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  for (std::size_t k = 1; k < fixed_pos.size() && u.isZero(); ++k)
    if ((fixed_pos[k] - p0).norm() > 1e-6) u = (fixed_pos[k] - p0).normalized();
  frame.pin_point = p0;
  frame.pin_rotation = min_rotation_from_x(u);
  const Eigen::Vector3d e2 = frame.pin_rotation * kY;
  const Eigen::Vector3d e3 = frame.pin_rotation * kZ;
  if (!others.empty()) {
    set_free(frame.params[static_cast<std::size_t>(others[0])], p0, {u, e2});
    frame.normalizations.push_back({{others[0]}, p0, e2, half_turn(u), false});
  }
  if (others.size() > 1) frame.normalizations.push_back({{others[1]}, p0, e3, reflection(e3), true});
}

// Fixed anchors that pin all but a mirror image: its line (2-D) or plane (3-D) decides it.
void mirror_params(const std::vector<int>& others, const std::vector<Eigen::Vector3d>& fixed_pos, FrameModel& frame) {
  const Eigen::Vector3d p0 = fixed_pos[0];
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  if (frame.dims == 2) {
    for (std::size_t k = 1; k < fixed_pos.size() && normal.isZero(); ++k)
      if ((fixed_pos[k] - p0).norm() > 1e-6) {
        const Eigen::Vector3d u = (fixed_pos[k] - p0).normalized();
        normal = Eigen::Vector3d(-u.y(), u.x(), 0.0);
      }
  } else {
    std::size_t k1 = 1;
    while (k1 < fixed_pos.size() && (fixed_pos[k1] - p0).norm() <= 1e-6) ++k1;
    for (std::size_t k = k1 + 1; k < fixed_pos.size() && normal.isZero(); ++k) {
      const Eigen::Vector3d c = (fixed_pos[k1] - p0).cross(fixed_pos[k] - p0);
      if (c.norm() > 1e-6) normal = c.normalized();
    }
  }
  if (!others.empty()) frame.normalizations.push_back({others, p0, normal, reflection(normal), true});
}

}  // namespace

bool build_frame(const std::vector<AnchorSpec>& anchors, int dims, FrameModel& frame,
                 std::string& reason) {
  frame = FrameModel{};
  frame.dims = dims;
  frame.params.assign(anchors.size(), AnchorParam{});
  std::vector<int> others;
  std::vector<Eigen::Vector3d> fixed_pos;
  if (!split_fixed(anchors, dims, frame, others, fixed_pos, reason)) return false;
  frame.order = frame.fixed;
  frame.order.insert(frame.order.end(), others.begin(), others.end());
  const int nf = static_cast<int>(frame.fixed.size());
  const int rank = affine_rank(fixed_pos, dims);
  if (nf >= 2 && rank == 0) {
    reason = "fixed anchors " + std::to_string(anchors[static_cast<std::size_t>(frame.fixed[0])].id) +
             " and " + std::to_string(anchors[static_cast<std::size_t>(frame.fixed[1])].id) +
             " are at the same position";
    return false;
  }
  if (nf == 0) frame.kind = FrameKind::Gauge;
  else if (rank == 0) frame.kind = FrameKind::OneFixed;
  else if (dims == 3 && rank == 1) frame.kind = FrameKind::TwoFixedAxis;
  else if (rank == dims - 1) frame.kind = FrameKind::Mirror;
  else frame.kind = FrameKind::Pinned;

  // Defaults: fixed anchors pinned, others fully free.
  for (int i : frame.fixed) frame.params[static_cast<std::size_t>(i)].origin = *anchors[static_cast<std::size_t>(i)].position;
  for (int i : others) {
    AnchorParam& a = frame.params[static_cast<std::size_t>(i)];
    if (dims == 2) set_free(a, {0, 0, planar_height(anchors[static_cast<std::size_t>(i)])}, {kX, kY});
    else set_free(a, Eigen::Vector3d::Zero(), {kX, kY, kZ});
  }
  if (frame.kind == FrameKind::Gauge || frame.kind == FrameKind::OneFixed) gauge_params(anchors, frame);
  else if (frame.kind == FrameKind::TwoFixedAxis) two_fixed_axis_params(others, fixed_pos, frame);
  else if (frame.kind == FrameKind::Mirror) mirror_params(others, fixed_pos, frame);

  int offset = 0;
  for (auto& a : frame.params) {
    a.offset = offset;
    offset += a.nfree;
  }
  frame.nfree = offset;
  return true;
}

bool normalize(const FrameModel& frame, std::vector<Eigen::Vector3d>& p,
               const std::vector<std::optional<Eigen::Vector3d>>* previous) {
  bool chosen_by_previous = false;
  for (const Normalization& nz : frame.normalizations) {
    bool flip = false;
    bool decided = false;
    if (nz.is_reflection && previous) {
      double keep = 0.0, mirrored = 0.0;
      int common = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (!(*previous)[i]) continue;
        ++common;
        keep += (p[i] - *(*previous)[i]).squaredNorm();
        mirrored += (apply(nz, p[i]) - *(*previous)[i]).squaredNorm();
      }
      if (common > 0) {
        flip = mirrored < keep;
        decided = chosen_by_previous = true;
      }
    }
    if (!decided) {  // the side the others' centroid is on
      double side = 0.0;
      for (int sidx : nz.subjects) side += (p[static_cast<std::size_t>(sidx)] - nz.point).dot(nz.normal);
      flip = side < 0.0;
    }
    if (flip)
      for (auto& x : p) x = apply(nz, x);
  }
  return chosen_by_previous;
}

void align_to_frame(const FrameModel& frame, const std::vector<AnchorSpec>& anchors,
                    std::vector<Eigen::Vector3d>& x,
                    const std::vector<std::optional<Eigen::Vector3d>>* previous) {
  const int dims = frame.dims;
  const std::size_t n = x.size();
  if (dims == 2)
    for (std::size_t i = 0; i < n; ++i) x[i].z() = 0.0;
  if (frame.kind == FrameKind::Gauge || frame.kind == FrameKind::OneFixed ||
      frame.kind == FrameKind::TwoFixedAxis) {
    const auto& s = frame.order;
    const Eigen::Vector3d s0 = x[static_cast<std::size_t>(s[0])];
    Eigen::Vector3d e1 = x[static_cast<std::size_t>(s[1])] - s0;
    if (e1.norm() < 1e-12) e1 = kX;
    e1.normalize();
    Eigen::Matrix3d e;
    if (dims == 2) {
      e.col(0) = e1;
      e.col(1) = Eigen::Vector3d(-e1.y(), e1.x(), 0.0);
      e.col(2) = kZ;
    } else {
      Eigen::Vector3d e2 = x[static_cast<std::size_t>(s[2])] - s0;
      e2 -= e2.dot(e1) * e1;
      if (e2.norm() < 1e-12) e2 = e1.unitOrthogonal();
      e2.normalize();
      e.col(0) = e1;
      e.col(1) = e2;
      e.col(2) = e1.cross(e2);
    }
    const Eigen::Matrix3d to_map = frame.pin_rotation * e.transpose();
    const Eigen::Vector3d base = dims == 2 ? flat(frame.pin_point) : frame.pin_point;
    for (auto& p : x) p = base + to_map * (p - s0);
  } else {
    // Orthogonal Procrustes of the fixed anchors onto their given positions (mirror allowed).
    Eigen::Vector3d cs = Eigen::Vector3d::Zero(), ct = Eigen::Vector3d::Zero();
    for (int i : frame.fixed) {
      cs += x[static_cast<std::size_t>(i)];
      const Eigen::Vector3d t = *anchors[static_cast<std::size_t>(i)].position;
      ct += dims == 2 ? flat(t) : t;
    }
    cs /= static_cast<double>(frame.fixed.size());
    ct /= static_cast<double>(frame.fixed.size());
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    for (int i : frame.fixed) {
      const Eigen::Vector3d t = *anchors[static_cast<std::size_t>(i)].position;
      h += (x[static_cast<std::size_t>(i)] - cs) * ((dims == 2 ? flat(t) : t) - ct).transpose();
    }
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    if (dims == 2) {
      Eigen::JacobiSVD<Eigen::Matrix2d> svd(h.topLeftCorner<2, 2>(), Eigen::ComputeFullU | Eigen::ComputeFullV);
      r.topLeftCorner<2, 2>() = svd.matrixV() * svd.matrixU().transpose();
    } else {
      Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
      r = svd.matrixV() * svd.matrixU().transpose();
    }
    for (auto& p : x) p = ct + r * (p - cs);
  }
  if (dims == 2)
    for (std::size_t i = 0; i < n; ++i) x[i].z() = planar_height(anchors[i]);
  // Snap onto the parameterisation before deciding the discrete symmetries.
  for (std::size_t i = 0; i < n; ++i) {
    const AnchorParam& a = frame.params[i];
    const Eigen::Vector3d rel = x[i] - a.origin;
    Eigen::Vector3d snapped = a.origin;
    for (int k = 0; k < a.nfree; ++k) snapped += a.basis.col(k) * a.basis.col(k).dot(rel);
    x[i] = snapped;
  }
  normalize(frame, x, previous);
}

void project(const FrameModel& frame, const std::vector<Eigen::Vector3d>& p, Eigen::VectorXd& q) {
  q.resize(frame.nfree);
  for (std::size_t i = 0; i < frame.params.size(); ++i) {
    const AnchorParam& a = frame.params[i];
    for (int k = 0; k < a.nfree; ++k) q(a.offset + k) = a.basis.col(k).dot(p[i] - a.origin);
  }
}

void positions_of(const FrameModel& frame, const Eigen::VectorXd& q, std::vector<Eigen::Vector3d>& p) {
  p.resize(frame.params.size());
  for (std::size_t i = 0; i < frame.params.size(); ++i) p[i] = frame.position(static_cast<int>(i), q);
}

}  // namespace uwb::calibration::detail
