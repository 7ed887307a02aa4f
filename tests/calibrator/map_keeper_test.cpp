// The calibrator's one belief of the map (MapKeeper), DDS-free: where the first map comes from,
// the calibration_id sequence across a restored state, rounds fused in a surveyed frame (and
// refused when they cannot be), tag traffic that refines a taped map through trials, and the
// state file that keeps the joint covariance. Simulated truth: 8 anchors on a 7 x 6 m room, three
// tags walking at 0.97 m, each device with its own range offset.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "uwb/calibration/map_trial.hpp"
#include "uwb/calibrator_node/map_keeper.hpp"
#include "uwb/calibrator_node/state_file.hpp"
#include "uwb/config/deployment.hpp"

namespace uwb::calibrator_node {
namespace {

const double kX[] = {-3.5, 0.0, 3.5, 3.5, 3.5, 0.0, -3.5, -3.5};
const double kY[] = {3.0, 3.0, 3.0, 0.0, -3.0, -3.0, -3.0, 0.0};
constexpr double kTapeErrorM = 0.2;

Eigen::Vector3d truth(int i) { return {kX[i], kY[i], 1.04}; }

// The anchors as taped: each 0.2 m off in a seeded random direction, sigma 0.3 m.
config::Deployment taped_deployment(unsigned seed, double refine_period_s = 5.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI);
  std::string yaml = "network: keeper\nanchors:\n";
  for (int i = 0; i < 8; ++i) {
    const double t = angle(rng);
    const Eigen::Vector3d p = truth(i) + kTapeErrorM * Eigen::Vector3d(std::cos(t), std::sin(t), 0.0);
    char line[160];
    std::snprintf(line, sizeof line, "  - {id: %d, position: [%.4f, %.4f, %.4f], position_sigma_m: 0.3}\n", i + 1,
                  p.x(), p.y(), p.z());
    yaml += line;
  }
  yaml += "calibrator: {period_s: 0, refine_period_s: " + std::to_string(refine_period_s) +
          "}\nlocalizer: {dimensions: 2, tag_height: 0.97}\n";
  return config::parse_deployment(yaml, "keeper.yaml", ".");
}

// Tag t's update k (10 Hz) on a smooth path: true distance + the devices' offsets + a pair error
// that holds over 0.5 m of path + white noise.
calibration::TagUpdate tag_update(int t, int k, std::mt19937& rng) {
  const double s = 0.05 * k;
  const Eigen::Vector3d x(2.8 * std::sin(0.37 * s + 2.0 * t), 2.4 * std::cos(0.23 * s + 1.3 * t), 0.97);
  std::normal_distribution<double> white(0.0, 0.03), pair(0.0, 0.04);
  std::mt19937 pair_rng(static_cast<unsigned>(1000 * t + std::lround(s / 0.5)));
  calibration::TagUpdate u{static_cast<std::uint16_t>(100 + t), 1000.0 + 0.1 * k, {}};
  for (int a = 0; a < 8; ++a) {
    const double offset = 0.15 + 0.02 * (a % 3) + 0.18;  // the anchor's and the tag's
    u.ranges.push_back({static_cast<std::uint16_t>(a + 1), (x - truth(a)).norm() + offset + pair(pair_rng) + white(rng),
                        0.03});
  }
  return u;
}

double mean_error(const std::vector<calibration::AnchorEstimate>& map) {
  double sum = 0.0;
  for (const auto& a : map) sum += (a.position - truth(a.id - 1)).head<2>().norm();
  return sum / static_cast<double>(map.size());
}

TEST(MapKeeper, TheSurveyIsTheFirstMapAndIdsContinueAfterARestoredOne) {
  const config::Deployment d = taped_deployment(1);
  std::string note;
  MapKeeper fresh(d);
  const auto first = fresh.start(std::nullopt, 10.0, note);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->calibration_id, 1u);
  EXPECT_EQ(first->anchors.size(), 8u);

  StoredMap stored = *first;
  stored.calibration_id = 7;
  MapKeeper restarted(d);
  const auto restored = restarted.start(stored, 20.0, note);
  ASSERT_TRUE(restored.has_value());
  EXPECT_EQ(note, "restored");
  EXPECT_EQ(restored->calibration_id, 7u);

  stored.anchors.pop_back();  // another deployment's state: the survey, with the ids continued
  MapKeeper other(d);
  const auto survey = other.start(stored, 20.0, note);
  ASSERT_TRUE(survey.has_value());
  EXPECT_EQ(survey->calibration_id, 8u);
  EXPECT_NE(note.find("not this deployment's"), std::string::npos) << note;
}

TEST(MapKeeper, ARoundThatCannotBeFusedWithTheSurveyIsRefusedAndTheMapStays) {
  const config::Deployment d = taped_deployment(2);
  MapKeeper keeper(d);
  std::string note;
  ASSERT_TRUE(keeper.start(std::nullopt, 10.0, note));
  ASSERT_TRUE(keeper.surveyed_frame());
  // A "solved" round whose every pair its solve discounted: nothing is left to fuse.
  calibration::Result round;
  round.ok = true;
  std::vector<calibration::PairRange> pairs;
  for (int i = 1; i < 8; ++i) {
    pairs.push_back({1, static_cast<std::uint16_t>(i + 1), (truth(0) - truth(i)).norm(), 0.02, 5});
    round.discounted.push_back({1, static_cast<std::uint16_t>(i + 1), 1.0});
  }
  for (int i = 0; i < 8; ++i) round.anchors.push_back({static_cast<std::uint16_t>(i + 1)});
  EXPECT_FALSE(keeper.accept_round(pairs, round, 3, 1000.0, 11.0, note).has_value());
  EXPECT_NE(note.find("could not be fused"), std::string::npos) << note;
  EXPECT_EQ(keeper.current()->calibration_id, 1u);
  EXPECT_EQ(keeper.last_id(), 1u);
}

// Over seeded tapes: the tags' traffic yields refined maps that passed their trials, each closer
// to the truth than the tape, in increasing calibration_id.
TEST(MapKeeper, TagTrafficRefinesATapedMapThroughTrials) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const config::Deployment d = taped_deployment(seed);
    MapKeeper keeper(d);
    std::string note;
    const auto first = keeper.start(std::nullopt, 10.0, note);
    ASSERT_TRUE(first);
    const double taped = mean_error(first->anchors);
    std::mt19937 rng(seed);
    uint32_t last_id = first->calibration_id;
    int published = 0;
    for (int k = 0; k < 600; ++k)
      for (int t = 0; t < 3; ++t)
        if (const auto map = keeper.on_tag_update(tag_update(t, k, rng), 10.0 + 0.1 * k, note)) {
          EXPECT_EQ(map->calibration_id, last_id + 1);
          last_id = map->calibration_id;
          ++published;
          EXPECT_EQ(map->joint.rows(), 32);
        }
    const KeeperStats s = keeper.stats();
    EXPECT_GE(published, 2) << "seed " << seed << ": " << s.last;
    EXPECT_EQ(s.refined_maps, static_cast<uint64_t>(published));
    EXPECT_LE(s.refined_maps + s.held_back, s.candidates);
    EXPECT_LT(mean_error(keeper.current()->anchors), 0.5 * taped) << "seed " << seed;
  }
}

TEST(MapTrial, AJumpBeyondBothCovariancesIsHeldBackAtOnce) {
  std::vector<calibration::AnchorEstimate> in_use, jumped;
  for (int i = 0; i < 8; ++i) {
    calibration::AnchorEstimate a{static_cast<std::uint16_t>(i + 1)};
    a.position = truth(i);
    a.covariance = 0.01 * 0.01 * Eigen::Matrix3d::Identity();
    in_use.push_back(a);
  }
  jumped = in_use;
  jumped[3].position.x() += 0.5;
  calibration::MapTrial trial(calibration::tag_fix_options(refiner_options(taped_deployment(1))));
  trial.propose(jumped, in_use);
  EXPECT_EQ(trial.verdict(), calibration::MapTrial::Verdict::kFailed);
  EXPECT_NE(trial.reason().find("anchor 4"), std::string::npos) << trial.reason();
}

// The held-out fit decides: a map with one anchor 0.3 m off loses to the true one, and the true
// one wins against it, on the same updates.
TEST(MapTrial, TheMapTheUpdatesFitBetterWins) {
  std::vector<calibration::AnchorEstimate> right, wrong;
  for (int i = 0; i < 8; ++i) {
    calibration::AnchorEstimate a{static_cast<std::uint16_t>(i + 1)};
    a.position = truth(i);
    a.covariance = 0.3 * 0.3 * Eigen::Matrix3d::Identity();
    a.range_offset = 0.15 + 0.02 * (i % 3);
    right.push_back(a);
  }
  wrong = right;
  wrong[2].position.y() -= 0.3;
  const auto options = calibration::tag_fix_options(refiner_options(taped_deployment(1)));
  for (const bool candidate_right : {false, true}) {
    calibration::MapTrial trial(options);
    trial.propose(candidate_right ? right : wrong, candidate_right ? wrong : right);
    std::mt19937 rng(9);
    calibration::MapTrial::Verdict v = calibration::MapTrial::Verdict::kPending;
    for (int k = 0; v == calibration::MapTrial::Verdict::kPending && k < 100; ++k) v = trial.add(tag_update(k % 3, k, rng));
    EXPECT_EQ(v, candidate_right ? calibration::MapTrial::Verdict::kPassed : calibration::MapTrial::Verdict::kFailed)
        << trial.reason();
  }
}

TEST(StateFile, KeepsTheJointCovariance) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "uwb_keeper_state_test.yaml";
  StoredMap map;
  map.calibration_id = 4;
  for (int i = 0; i < 3; ++i) map.anchors.push_back({static_cast<std::uint16_t>(i + 1)});
  map.joint = Eigen::MatrixXd::Random(12, 12);
  map.joint = (map.joint * map.joint.transpose()).eval();
  save_state(path.string(), map);
  const auto back = load_state(path.string());
  ASSERT_TRUE(back.has_value());
  ASSERT_EQ(back->joint.rows(), 12);
  EXPECT_LT((back->joint - map.joint).cwiseAbs().maxCoeff(), 1e-15);
  map.joint.resize(0, 0);  // a map without one has none in the file
  save_state(path.string(), map);
  EXPECT_EQ(load_state(path.string())->joint.size(), 0);
  {
    std::ofstream f(path, std::ios::app);
    f << "joint_covariance: [1, 2, 3]\n";  // not 12 x 12
  }
  try {
    load_state(path.string());
    ADD_FAILURE() << "a joint covariance of the wrong size was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("joint_covariance: needs 144 values"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace uwb::calibrator_node
