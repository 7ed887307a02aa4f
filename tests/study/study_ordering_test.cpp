// The study as scripts/study.sh runs it (20 seeded runs x 1000 steps, ~4 s): the ordering the
// issue asks for, and seeded determinism. (On the dwm1001 model 6 runs x 200 steps no longer
// separate robust from paper: the pair errors that hold for a whole run dominate them.)
#include "report.hpp"

#include <gtest/gtest.h>

#include <string>

namespace uwb::study {
namespace {

StudyOptions quick() {
  StudyOptions o;
  o.runs = 20;
  o.run.steps = 1000;
  o.seed = 1;
  o.trigger_sigmas_m = {0.10};
  return o;
}

const MethodResult& get(const std::vector<MethodResult>& rs, Case c, Method m) {
  for (const auto& r : rs)
    if (r.scenario == c && r.method.method == m) return r;
  throw std::runtime_error("missing result");
}

class StudyQuick : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { results_ = new std::vector<MethodResult>(run_study(quick())); }
  static void TearDownTestSuite() {
    delete results_;
    results_ = nullptr;
  }
  static std::vector<MethodResult>* results_;
};
std::vector<MethodResult>* StudyQuick::results_ = nullptr;

TEST_F(StudyQuick, RealisticRobustBeatsPaperAndBothBeatNoRecalibration) {
  const auto& paper = get(*results_, Case::Realistic, Method::Paper);
  const auto& robust = get(*results_, Case::Realistic, Method::Robust);
  const auto& none = get(*results_, Case::Realistic, Method::None);
  RecordProperty("paper_tag_mean", std::to_string(paper.tag.mean));
  RecordProperty("robust_tag_mean", std::to_string(robust.tag.mean));
  RecordProperty("none_tag_mean", std::to_string(none.tag.mean));
  RecordProperty("paper_anchor_mean", std::to_string(paper.anchor.mean));
  RecordProperty("robust_anchor_mean", std::to_string(robust.anchor.mean));
  // Measured (dwm1001 model): tags 0.139 vs 0.151 m (p95 0.329 vs 0.386), anchors 0.225 vs 0.260 m.
  EXPECT_LT(robust.tag.mean, 0.97 * paper.tag.mean);
  EXPECT_LT(robust.tag.p95, 0.9 * paper.tag.p95);
  EXPECT_LT(robust.anchor.mean, 0.92 * paper.anchor.mean);
  EXPECT_GT(none.tag.mean, 1.5 * paper.tag.mean);
  EXPECT_GT(none.tag.mean, 2.0 * robust.tag.mean);
}

TEST_F(StudyQuick, CleanBothRecalibratingMethodsFarBetterThanNone) {
  const auto& paper = get(*results_, Case::Clean, Method::Paper);
  const auto& robust = get(*results_, Case::Clean, Method::Robust);
  const auto& none = get(*results_, Case::Clean, Method::None);
  EXPECT_GT(none.tag.mean, 2.0 * paper.tag.mean);
  EXPECT_GT(none.tag.mean, 2.0 * robust.tag.mean);
  // Clean LOS: no outliers, no offset; robust must not lose more than 10 % to plain least squares.
  EXPECT_LT(robust.tag.mean, 1.1 * paper.tag.mean);
}

TEST_F(StudyQuick, OdometryTriggerCalibratesLessAtComparableError) {
  const auto& robust = get(*results_, Case::Clean, Method::Robust);
  const auto& odo = get(*results_, Case::Clean, Method::Odometry);
  RecordProperty("robust_cal_per_min", std::to_string(robust.calibrations_per_minute));
  RecordProperty("odometry_cal_per_min", std::to_string(odo.calibrations_per_minute));
  EXPECT_LT(odo.calibrations_per_minute, 0.8 * robust.calibrations_per_minute);
  EXPECT_LT(odo.tag.mean, 1.05 * robust.tag.mean);
}

TEST_F(StudyQuick, ErrorsStayAboveTheirBounds) {
  for (const auto& r : *results_) {
    EXPECT_GT(r.tag.rms, r.tag_crlb_m) << r.method.label();
    EXPECT_GT(r.anchor_rms_all_m, 0.0) << r.method.label();
    EXPECT_GT(r.tag_crlb_m, 0.0) << r.method.label();
  }
}

TEST(StudyDeterminism, SameSeedSameNumbersOtherSeedOthers) {
  StudyOptions o = quick();
  o.runs = 2;
  o.run.steps = 60;
  const auto a = run_study(o);
  const auto b = run_study(o);
  o.seed = 2;
  const auto c = run_study(o);
  ASSERT_EQ(a.size(), b.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].tag.mean, b[i].tag.mean);
    EXPECT_EQ(a[i].anchor.mean, b[i].anchor.mean);
    EXPECT_EQ(a[i].calibrations_per_minute, b[i].calibrations_per_minute);
    differs = differs || a[i].tag.mean != c[i].tag.mean;
  }
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace uwb::study
