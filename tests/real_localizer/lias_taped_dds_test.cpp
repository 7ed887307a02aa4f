// The LIAS fast run on a taped map through the real uwb_calibrator and uwb_localizer processes
// over loopback DDS: the deployment gives every anchor 0.2 m off in a random direction (seed 1) as
// a survey (position without fixed: true, position_sigma_m 0.3), no inter-anchor ranges. The
// calibrator publishes the survey as its first map at start-up, then refines it from the tag
// ranges it hears on /uwb/ranges (refine_period_s 5); the localizer fixes every update on the
// newest map. The run is replayed at 10x its recorded pace (the refinement runs on the
// calibrator's 100 ms timer, on the ranges' stamps). Scored in the survey's frame, as
// lias_taped_map_test.cpp (the same session in process).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <thread>

#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>
#include <uwb_msgs/msg/TagFixPubSubTypes.h>

#include "dds_replay.hpp"
#include "domains.hpp"
#include "process.hpp"
#include "taped_map_session.hpp"
#include "uwb/dds/convert.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/topics.hpp"
#include "uwb/dds/writer.hpp"

namespace uwb::real_data {
namespace {

using namespace std::chrono_literals;
namespace msg = uwb_msgs::msg;


// The run's parameters; UWB_TAPED_SEED, UWB_TAPED_SPEEDUP, UWB_TAPED_DIMS and UWB_TAPED_REFINE_S
// override them (to run the matrix by hand: the same test at other seeds, paces and dimensions).
double setting(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atof(v) : fallback;
}
// UWB_TAPED_DOMAIN: another domain, so that runs by hand do not meet the test suite's.
const int kDomain = static_cast<int>(setting("UWB_TAPED_DOMAIN", uwb::test::domain::kTapedMapRealRun));
const unsigned kSeed = static_cast<unsigned>(setting("UWB_TAPED_SEED", 1));
const double kSpeedUp = setting("UWB_TAPED_SPEEDUP", 10.0);
const int kDims = static_cast<int>(setting("UWB_TAPED_DIMS", 3));
const double kRefineS = setting("UWB_TAPED_REFINE_S", 5.0);

std::string deployment(const std::vector<calibration::AnchorEstimate>& taped) {
  std::string d = "domain_id: " + std::to_string(kDomain) + "\nnetwork: lias\nanchors:\n";
  char line[200];
  for (const auto& a : taped) {
    std::snprintf(line, sizeof line, "  - {id: %u, position: [%.4f, %.4f, %.4f], position_sigma_m: 0.3}\n", a.id,
                  a.position.x(), a.position.y(), a.position.z());
    d += line;
  }
  std::snprintf(line, sizeof line,
                "calibrator: {period_s: 0, dimensions: 2, refine_period_s: %g}\nlocalizer: {dimensions: %d, "
                "tag_height: 0.971}\n",
                kRefineS, kDims);
  return d + line;
}

struct Collected {
  std::mutex mutex;
  std::map<FixKey, msg::TagFix> fixes;
  int probe_fixes = 0;
  int maps = 0;
  std::size_t count() {
    std::lock_guard<std::mutex> lock(mutex);
    return fixes.size();
  }
};

// Replays at kSpeedUp x the recorded pace, never more than 50 updates ahead of the fixes.
void replay_paced(const real_data::Run& run, dds::Writer<msg::RangeArrayPubSubType>& ranges, Collected& got,
                  const test::Process& localizer) {
  const auto t0 = std::chrono::steady_clock::now();
  const double s0 = run.updates.front().stamp_s;
  std::size_t sent = 0;
  for (const TagUpdate& u : run.updates) {
    std::this_thread::sleep_until(t0 + std::chrono::duration<double>((u.stamp_s - s0) / kSpeedUp));
    ASSERT_TRUE(ranges.publish(ranges_of(u, "lias")));
    if (++sent > got.count() + 50) {
      ASSERT_TRUE(test::eventually([&] { return got.count() + 10 >= sent; }, 10s)) << localizer.output();
    }
  }
}

struct Scored {
  int matched = 0;
  double mean = 0.0, late = 0.0, covered[2] = {0.0, 0.0};
};

// In the survey's frame (taped_map_session.hpp: the truth moved by the best rigid motion of the
// surveyed anchors onto the taped ones); `mocap`: the mean in the motion-capture frame.
Scored score(const real_data::Run& run, Collected& got, const test::Rigid2d& into_survey, double& mocap) {
  std::lock_guard<std::mutex> lock(got.mutex);
  Scored s;
  int late_n = 0;
  for (std::size_t i = 0; i < run.updates.size(); ++i) {
    const auto it = got.fixes.find(key_of(run.updates[i]));
    if (it == got.fixes.end()) continue;
    ++s.matched;
    const Eigen::Vector3d p = dds::to_vector(it->second.position());
    mocap += (p - run.updates[i].truth).head<2>().norm() / static_cast<double>(run.updates.size());
    Eigen::Vector3d e = p - run.updates[i].truth;
    e.head<2>() = p.head<2>() - into_survey.apply(run.updates[i].truth.head<2>());
    const Eigen::Matrix3d cov = dds::from_row_major(it->second.covariance());
    s.mean += e.head<2>().norm();
    if (3 * i >= 2 * run.updates.size()) {
      s.late += e.head<2>().norm();
      ++late_n;
    }
    for (int k = 0; k < 2; ++k) s.covered[k] += std::fabs(e[k]) <= 3.0 * std::sqrt(cov(k, k)) ? 1.0 : 0.0;
  }
  const double n = std::max(1, s.matched);
  s.mean /= n;
  s.late /= std::max(1, late_n);
  for (double& c : s.covered) c /= n;
  return s;
}

TEST(LiasTapedOverDds, TheCalibratorRefinesATapedMapFromTheTagsAndTheLocalizerUsesIt) {
  const real_data::Run run = load_run(std::string(UWB_REAL_DATA_DIR) + "/lias_dynamic_fast");
  test::TempDir dir("lias_taped_dds");
  const auto taped = taped_map(run, 0.2, 0.3, kSeed);
  const std::string cfg = dir.write("deploy.yaml", deployment(taped));
  dds::ParticipantOptions po;
  po.domain_id = kDomain;
  po.name = "lias_taped_dds_test";
  dds::Participant participant(po);
  dds::Writer<msg::RangeArrayPubSubType> ranges(participant, dds::kRanges);
  Collected got;
  dds::Reader<msg::TagFixPubSubType> fixes(participant, dds::kTags, [&](const msg::TagFix& f) {
    std::lock_guard<std::mutex> lock(got.mutex);
    if (f.tag() == 0xfffe) ++got.probe_fixes;
    else got.fixes[FixKey{f.tag(), f.header().stamp().sec(), f.header().stamp().nanosec()}] = f;
  });
  dds::Reader<msg::AnchorMapPubSubType> maps(participant, dds::kAnchors, [&](const msg::AnchorMap&) {
    std::lock_guard<std::mutex> lock(got.mutex);
    ++got.maps;
  });
  const std::map<std::string, std::string> env{{"ROS_DOMAIN_ID", std::to_string(kDomain)}};
  test::Process calibrator("uwb_calibrator", {"--config", cfg}, dir.file("calibrator.log"), env);
  test::Process localizer("uwb_localizer", {"--config", cfg}, dir.file("localizer.log"), env);
  ASSERT_TRUE(test::eventually([&] { return ranges.matched_readers() >= 2 && fixes.matched_writers() > 0; }, 10s))
      << calibrator.output() << localizer.output();
  // The survey map reached the localizer and its fixes reach us: a probe tag, before the run.
  TagUpdate probe = run.updates.front();
  probe.tag = 0xfffe;
  probe.stamp_s -= 100.0;
  ASSERT_TRUE(test::eventually(
      [&] {
        probe.stamp_s += 0.01;
        ranges.publish(ranges_of(probe, "lias"));
        std::this_thread::sleep_for(50ms);
        std::lock_guard<std::mutex> lock(got.mutex);
        return got.probe_fixes > 0;
      },
      10s))
      << calibrator.output() << localizer.output();
  replay_paced(run, ranges, got, localizer);
  EXPECT_TRUE(test::eventually([&] { return got.count() >= run.updates.size(); }, 20s))
      << got.count() << " fixes of " << run.updates.size() << "\n" << localizer.output();
  EXPECT_EQ(calibrator.stop(), 0);
  EXPECT_EQ(localizer.stop(), 0);
  double mocap = 0.0;
  const Scored s = score(run, got, survey_frame(run, taped), mocap);
  std::printf("[lias taped dds] seed %u, %gx, %d-D, refine %g s: ", kSeed, kSpeedUp, kDims, kRefineS);
  std::printf("%d of %zu updates fixed; survey frame: horizontal mean %.4f m, last third %.4f m, "
              "3-sigma coverage x %.1f %% y %.1f %%; mocap frame: mean %.4f m (the survey's frame error %.3f m); "
              "%d maps\n",
              s.matched, run.updates.size(), s.mean, s.late, 100.0 * s.covered[0], 100.0 * s.covered[1], mocap,
              frame_error(run, taped), got.maps);
  EXPECT_EQ(s.matched, static_cast<int>(run.updates.size()));
  EXPECT_LE(s.mean, 0.08);
  EXPECT_LE(s.late, 0.075);
  EXPECT_GE(s.covered[0], 0.95);
  EXPECT_GE(s.covered[1], 0.95);
  EXPECT_GE(got.maps, 3);  // the survey, then refined maps
  EXPECT_NE(calibrator.output().find("refined from"), std::string::npos) << calibrator.output();
}

}  // namespace
}  // namespace uwb::real_data
