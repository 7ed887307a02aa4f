#include "frame_model.hpp"
#include "initial_guess.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <limits>

namespace uwb::calibration::detail {

bool mds_start(const std::vector<AnchorSpec>& anchors, int dims, const MeasurementSet& set,
                       MdsWorkspace& ws, std::vector<Eigen::Vector3d>& points,
                       double& weakest_extent, std::string& reason) {
  const Eigen::Index n = static_cast<Eigen::Index>(anchors.size());
  ws.dist.setZero(n, n);
  ws.weight.setZero(n, n);
  for (const auto& m : set.list) {
    const double w = 1.0 / (m.sigma * m.sigma);
    ws.dist(m.i, m.j) += w * m.d;
    ws.weight(m.i, m.j) += w;
    ws.dist(m.j, m.i) += w * m.d;
    ws.weight(m.j, m.i) += w;
  }
  const double inf = std::numeric_limits<double>::infinity();
  bool missing = false;
  for (Eigen::Index a = 0; a < n; ++a) {
    for (Eigen::Index b = 0; b < n; ++b) {
      if (a == b) {
        ws.dist(a, b) = 0.0;
        continue;
      }
      const AnchorSpec& sa = anchors[static_cast<std::size_t>(a)];
      const AnchorSpec& sb = anchors[static_cast<std::size_t>(b)];
      if (ws.weight(a, b) > 0.0) {
        double d = ws.dist(a, b) / ws.weight(a, b);
        if (dims == 2) {
          const double dz = planar_height(sa) - planar_height(sb);
          d = std::sqrt(std::max(d * d - dz * dz, 0.0));
        }
        ws.dist(a, b) = d;
      } else if (sa.fixed && sb.fixed) {
        Eigen::Vector3d v = *sa.position - *sb.position;
        if (dims == 2) v.z() = 0.0;
        ws.dist(a, b) = v.norm();
      } else {
        ws.dist(a, b) = inf;
        missing = true;
      }
    }
  }
  if (missing) {  // Floyd-Warshall completion of missing pairs
    for (Eigen::Index k = 0; k < n; ++k)
      for (Eigen::Index a = 0; a < n; ++a) {
        const double dak = ws.dist(a, k);
        if (dak == inf) continue;
        for (Eigen::Index b = 0; b < n; ++b) {
          const double via = dak + ws.dist(k, b);
          if (via < ws.dist(a, b)) ws.dist(a, b) = via;
        }
      }
    for (Eigen::Index a = 0; a < n; ++a)
      for (Eigen::Index b = 0; b < n; ++b)
        if (ws.dist(a, b) == inf) {
          reason = "the range graph is disconnected: no chain of ranges links anchors " +
                   std::to_string(anchors[static_cast<std::size_t>(a)].id) + " and " +
                   std::to_string(anchors[static_cast<std::size_t>(b)].id);
          return false;
        }
  }
  // Double centring of the squared distances.
  ws.gram = ws.dist.cwiseAbs2();
  const Eigen::VectorXd row_mean = ws.gram.rowwise().mean();
  const double all_mean = row_mean.mean();
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = 0; b < n; ++b)
      ws.gram(a, b) = -0.5 * (ws.gram(a, b) - row_mean(a) - row_mean(b) + all_mean);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(ws.gram);
  if (es.info() != Eigen::Success) {
    reason = "classical MDS failed on the distance matrix";
    return false;
  }
  points.assign(anchors.size(), Eigen::Vector3d::Zero());
  for (int k = 0; k < dims; ++k) {
    const Eigen::Index col = n - 1 - k;  // eigenvalues ascending
    const double lambda = std::max(es.eigenvalues()(col), 0.0);
    const double s = std::sqrt(lambda);
    for (Eigen::Index a = 0; a < n; ++a) points[static_cast<std::size_t>(a)](k) = s * es.eigenvectors()(a, col);
  }
  weakest_extent = std::sqrt(std::max(es.eigenvalues()(n - dims), 0.0) / static_cast<double>(n));
  return true;
}

}  // namespace uwb::calibration::detail
