// The LIAS static run (tests/data/real/lias_static_pos4) through the real uwb_localizer process
// over loopback DDS: the surveyed map on /uwb/anchors, every tag update on /uwb/ranges with its
// recorded time; the TagFix coming back are scored against the truth like the library replay
// (test_lias_static): every update fixed, mean horizontal error <= 0.083 m, p95 <= 0.135 m,
// 3-sigma coverage >= 95 % per axis, and the node logs each tag's offset estimate and the anchor
// offsets it learns (AnchorOffsetLearner: on this static run they do not move the fixes, see
// test_lias_static's AnchorOffsetVariants).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include "domains.hpp"
#include "localizer_session.hpp"
#include "real_data.hpp"
#include "uwb/dds/convert.hpp"
#include "uwb/dds/stamp.hpp"

namespace uwb::real_data {
namespace {

namespace msg = uwb_msgs::msg;

constexpr int kDomain = uwb::test::domain::kLocalizerRealRun;

msg::AnchorMap map_of(const Run& run) {
  msg::AnchorMap m;
  m.header(dds::make_header("lias"));
  m.calibration_id(1);
  for (const auto& [id, p] : run.anchors) {
    msg::Anchor a;
    a.id(id);
    a.position(dds::to_point(p));
    a.is_fixed(true);
    m.anchors().push_back(a);
  }
  return m;
}

// The data set's localizer settings (3-D: tag_height also gives the default height prior).
std::string deployment(int dims, int domain) {
  std::string d = "domain_id: " + std::to_string(domain) + "\nnetwork: lias\nanchors:\n";
  for (int id = 1; id <= 8; ++id) d += "  - {id: " + std::to_string(id) + "}\n";
  return d + "localizer: {dimensions: " + std::to_string(dims) + ", tag_height: 0.971}\n";
}

class LiasOverDds : public ::testing::TestWithParam<int> {};

TEST_P(LiasOverDds, EveryUpdateFixedAsInTheLibraryReplay) {
  const int dims = GetParam();
  const int domain = dims == 3 ? uwb::test::domain::kLocalizerRealRun3d : kDomain;
  const real_data::Run run = load_run(std::string(UWB_REAL_DATA_DIR) + "/lias_static_pos4");
  LocalizerSession session("lias_dds", deployment(dims, domain), domain, "lias");
  const std::string started = session.start(map_of(run), run.updates.front());
  ASSERT_TRUE(started.empty()) << started;
  const std::string replayed = session.replay(run);
  EXPECT_TRUE(replayed.empty()) << replayed;
  EXPECT_EQ(session.stop(), 0);

  const std::map<FixKey, msg::TagFix> fixes = session.fixes();
  double sum = 0.0;
  std::vector<double> horizontal;
  int covered[3] = {0, 0, 0}, matched = 0;
  for (const TagUpdate& u : run.updates) {
    const auto it = fixes.find(key_of(u));
    if (it == fixes.end()) continue;
    ++matched;
    const Eigen::Vector3d error = dds::to_vector(it->second.position()) - u.truth;
    const Eigen::Matrix3d cov = dds::from_row_major(it->second.covariance());
    sum += error.head<2>().norm();
    horizontal.push_back(error.head<2>().norm());
    for (int k = 0; k < dims; ++k) covered[k] += std::fabs(error[k]) <= 3.0 * std::sqrt(cov(k, k));
  }
  const double n = std::max(1, matched);
  std::sort(horizontal.begin(), horizontal.end());
  const auto quantile = [&](double q) {
    return horizontal.empty() ? NAN : horizontal[static_cast<std::size_t>(q * (horizontal.size() - 1) + 0.5)];
  };
  std::printf("[lias dds] %d-D uwb_localizer: %d of %zu updates fixed, horizontal mean %.4f median "
              "%.4f p95 %.4f m, 3-sigma coverage x %.1f %% y %.1f %% z %.1f %%\n",
              dims, matched, run.updates.size(), sum / n, quantile(0.5), quantile(0.95),
              100.0 * covered[0] / n, 100.0 * covered[1] / n, dims == 3 ? 100.0 * covered[2] / n : 0.0);
  EXPECT_EQ(matched, static_cast<int>(run.updates.size()));
  EXPECT_LE(sum / n, 0.083);
  EXPECT_LE(quantile(0.95), 0.135);
  for (int k = 0; k < dims; ++k) EXPECT_GE(covered[k], 0.95 * n) << "axis " << k;
  EXPECT_NE(session.output().find("range offset"), std::string::npos) << session.output();
  EXPECT_NE(session.output().find("learnt anchor range offsets"), std::string::npos) << session.output();
}

INSTANTIATE_TEST_SUITE_P(Dimensions, LiasOverDds, ::testing::Values(2, 3));

}  // namespace
}  // namespace uwb::real_data
