// The demo, shortened: uwb_launch runs uwb_sim, the bridges, uwb_calibrator and uwb_localizer as
// real processes over loopback DDS (domain 140) with --report into a temp folder, and the report's
// CSV files are held against bounds derived from the simulated noise:
// - anchors (map frame = the paper's gauge of the true anchors, horizontal error): the RMS error
//   of the free anchors over all maps within 3 x the Cramer-Rao bound of the round (computed
//   here from the layout, sigma and samples per pair), plus the firmware's 1 cm truncation;
// - calibrations: at least (expected - 1) maps; tag fixes flowed (>= 5 per s) and their mean
//   error is within 3 x the tag's Cramer-Rao bound plus twice the mean drift of the anchor map
//   in use (anchors move between calibrations; that error is the point of recalibrating).
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "domains.hpp"
#include "process.hpp"

namespace {
using namespace std::chrono_literals;

const int kDomain = uwb::test::domain::kDemoShort;
constexpr int kSteps = 24;
constexpr double kStepS = 0.5;
constexpr double kPeriodS = 3.0;
// Ranging of the sim below.
constexpr double kAnchorSigma = 0.035, kAnchorSigmaPerM = 0.001, kQuantum = 0.01;
constexpr int kSamplesPerPair = 5;
constexpr double kTagSigma = 0.04, kTagSigmaPerM = 0.001;

const std::vector<Eigen::Vector2d> kAnchors = {{0, 0}, {8, 0}, {8, 6}, {0, 6}};

std::string demo_yaml(const std::string& dir) {
  std::ostringstream y;
  y << "domain_id: " << kDomain << "\nnetwork: demo\n"
    << "anchors:\n  - {id: 1, height: 0.3}\n  - {id: 2, height: 0.3}\n  - {id: 3, height: 0.3}\n  - {id: 4, height: 0.3}\n"
    << "calibrator: {dimensions: 2, measurements_per_pair: " << kSamplesPerPair << ", estimate_bias: false, period_s: "
    << kPeriodS << "}\n"
    << "localizer: {dimensions: 2, tag_height: 1.0}\n"
    << "devices:\n";
  for (int i = 1; i <= 4; ++i)
    y << "  - {port: " << dir << "/anchor" << i << ", protocol: tiers-autocal, role: anchor, id: " << i
      << ", range_offset: -0.3574}\n";
  y << "  - {port: " << dir << "/tag1, protocol: pans-shell, role: tag, id: 0x1A01}\n"
    << "  - {port: " << dir << "/tag2, protocol: pans-tlv, role: tag, id: 0x1A02}\n"
    << "sim:\n  seed: 7\n  step_s: " << kStepS << "\n  steps: " << kSteps << "\n  ground_truth: " << dir
    << "/ground_truth.csv\n  area: {min: [-5.0, -5.0, 0.0], max: [20.0, 12.0, 2.0]}\n  anchors:\n";
  const char* velocity[] = {"[0.08, 0.02, 0.0]", "[0.10, -0.02, 0.0]", "[0.06, 0.04, 0.0]", "[0.08, 0.00, 0.0]"};
  for (int i = 0; i < 4; ++i)
    y << "    - {id: " << i + 1 << ", position: [" << kAnchors[i].x() << ", " << kAnchors[i].y()
      << ", 0.3], motion: {model: paper, velocity: " << velocity[i] << ", noise: 0.03, max_step: 0.1}}\n";
  y << "  tags:\n    - {id: 0x1A01, position: [2.5, 2.0, 1.0], motion: {model: in_hull, noise: 0.01}}\n"
    << "    - {id: 0x1A02, position: [5.5, 4.0, 1.0], motion: {model: in_hull, noise: 0.01}}\n"
    << "  ranging:\n"
    << "    anchors: {sigma: " << kAnchorSigma << ", sigma_per_m: " << kAnchorSigmaPerM << ", offset: 0.3574, quantum: "
    << kQuantum << ", nlos_probability: 0.02, nlos_min: 0.3, nlos_max: 2.0, dropout_probability: 0.01}\n"
    << "    tags: {sigma: " << kTagSigma << ", sigma_per_m: " << kTagSigmaPerM
    << ", offset: 0.0, quantum: 0.001, nlos_probability: 0.02, nlos_min: 0.3, nlos_max: 2.0, dropout_probability: 0.02}\n"
    << "  pans: {max_anchors: 4, anchor_positions: initial}\n";
  return y.str();
}

using Rows = std::vector<std::map<std::string, std::string>>;
Rows read_csv(const std::string& file) {
  std::ifstream in(file);
  Rows rows;
  std::string line;
  std::vector<std::string> header;
  auto split = [](const std::string& s) {
    std::vector<std::string> f;
    std::stringstream ss(s);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    return f;
  };
  if (!std::getline(in, line)) return rows;
  header = split(line);
  while (std::getline(in, line)) {
    const auto f = split(line);
    std::map<std::string, std::string> r;
    for (size_t i = 0; i < header.size() && i < f.size(); ++i) r[header[i]] = f[i];
    rows.push_back(r);
  }
  return rows;
}

// CRLB of the free coordinates in the paper's gauge (a0 fixed, a1.y = 0) from one round of
// every ordered pair, each the mean of `samples` ranges of sigma + sigma_per_m d plus the
// quantisation's variance. Returns the RMS over the free anchors (1..n-1) of the per-anchor bound.
double anchor_crlb_rms(const std::vector<Eigen::Vector2d>& a) {
  const int n = static_cast<int>(a.size());
  // Free parameters: a1.x, then a2..a(n-1) x, y.
  const int p = 1 + 2 * (n - 2);
  auto index = [](int anchor, int axis) { return anchor == 1 ? (axis == 0 ? 0 : -1) : 1 + 2 * (anchor - 2) + axis; };
  Eigen::MatrixXd fim = Eigen::MatrixXd::Zero(p, p);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      const double d = (a[i] - a[j]).norm();
      const double s = kAnchorSigma + kAnchorSigmaPerM * d;
      const double var = s * s / kSamplesPerPair + kQuantum * kQuantum / 12.0;
      const Eigen::Vector2d u = (a[i] - a[j]) / d;
      Eigen::VectorXd g = Eigen::VectorXd::Zero(p);
      for (int axis = 0; axis < 2; ++axis) {
        if (i > 0 && index(i, axis) >= 0) g[index(i, axis)] += u[axis];
        if (j > 0 && index(j, axis) >= 0) g[index(j, axis)] -= u[axis];
      }
      fim += g * g.transpose() / var;
    }
  const Eigen::MatrixXd cov = fim.inverse();
  return std::sqrt(cov.trace() / (n - 1));
}

double tag_crlb(const std::vector<Eigen::Vector2d>& a, const Eigen::Vector2d& t) {
  Eigen::Matrix2d fim = Eigen::Matrix2d::Zero();
  for (const auto& p : a) {
    const double d = std::hypot((t - p).norm(), 0.7);  // tag at 1.0 m, anchors at 0.3 m
    const double s = kTagSigma + kTagSigmaPerM * d;
    const Eigen::Vector2d u = (t - p) / d;  // horizontal part of the unit vector
    fim += u * u.transpose() / (s * s);
  }
  return std::sqrt(fim.inverse().trace());
}

double num(const std::map<std::string, std::string>& r, const std::string& k) { return std::stod(r.at(k)); }

TEST(DemoShort, CalibratesLocalizesAndReports) {
  if (uwb::test::bin_dir().empty() || ::access((uwb::test::bin_dir() + "/uwb_bridge").c_str(), X_OK) != 0)
    GTEST_SKIP() << "uwb_bridge is not built yet: the demo needs it";
  uwb::test::TempDir dir("demo_short");
  const std::string yaml = dir.write("demo.yaml", demo_yaml(dir.path()));
  const std::string report = dir.file("report");
  uwb::test::Process launch("uwb_launch", {yaml, "--report", report, "--quiet"}, dir.file("launch.log"),
                            {{"ROS_DOMAIN_ID", std::to_string(kDomain)}});
  const auto status = launch.wait(60s);
  ASSERT_TRUE(status.has_value()) << "the short demo did not finish within 60 s\n" << launch.output();
  ASSERT_EQ(*status, 0) << launch.output();
  EXPECT_NE(launch.output().find("uwb_launch demo report"), std::string::npos) << launch.output();

  const Rows summary = read_csv(report + "/summary.csv");
  std::map<std::string, std::string> s;
  for (const auto& r : summary) s[r.at("metric")] = r.at("value");
  ASSERT_FALSE(s.empty()) << launch.output();
  EXPECT_EQ(s["steps_done"], std::to_string(kSteps)) << launch.output();
  EXPECT_EQ(s["restarts"], "0") << launch.output();

  // Calibrations: one every period over the run (the first at start-up), at least expected - 1.
  const Rows cal = read_csv(report + "/calibrations.csv");
  const int expected = static_cast<int>(kSteps * kStepS / kPeriodS);
  EXPECT_GE(static_cast<int>(cal.size()), expected - 1) << launch.output();

  // Anchors.
  const Rows maps = read_csv(report + "/anchor_maps.csv");
  double sq = 0;
  int n = 0;
  for (const auto& r : maps)
    if (r.at("counted") == "1") {
      sq += num(r, "error") * num(r, "error");
      ++n;
    }
  ASSERT_GT(n, 0) << launch.output();
  const double rms = std::sqrt(sq / n);
  const double crlb = anchor_crlb_rms(kAnchors);
  // The truncation to whole centimetres biases every range by -0.5 cm on average: a systematic
  // error the CRLB does not cover, bounded by about 1 cm per anchor for this layout.
  const double bound = 3.0 * crlb + kQuantum;
  RecordProperty("anchor_rms_m", std::to_string(rms));
  RecordProperty("anchor_crlb_m", std::to_string(crlb));
  EXPECT_LE(rms, bound) << "anchor RMS " << rms << " m, CRLB " << crlb << " m, n " << n << "\n" << launch.output();

  // Tags.
  const Rows fixes = read_csv(report + "/tag_fixes.csv");
  ASSERT_FALSE(fixes.empty()) << launch.output();
  EXPECT_GE(std::stod(s["fixes_per_second"]), 5.0) << launch.output();
  double tag_sum = 0;
  for (const auto& r : fixes) tag_sum += num(r, "error");
  const double tag_mean = tag_sum / static_cast<double>(fixes.size());
  const Rows drift = read_csv(report + "/anchor_drift.csv");
  double drift_sum = 0;
  int drift_n = 0;
  for (const auto& r : drift)
    if (r.at("anchor") != "1") {
      drift_sum += num(r, "error");
      ++drift_n;
    }
  ASSERT_GT(drift_n, 0);
  const double drift_mean = drift_sum / drift_n;
  const double tag_bound = 3.0 * tag_crlb(kAnchors, {4.0, 3.0}) + 2.0 * drift_mean;
  RecordProperty("tag_mean_m", std::to_string(tag_mean));
  EXPECT_LE(tag_mean, tag_bound) << "tag mean " << tag_mean << " m, anchor drift " << drift_mean << " m\n"
                                 << launch.output();
}

}  // namespace
