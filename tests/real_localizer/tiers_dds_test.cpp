// Issue #25's TIERS scenario (tiers_case.hpp) through the real uwb_localizer process over
// loopback DDS: the calibrated map (positions, covariances, range offsets) on /uwb/anchors, each
// tag update on /uwb/ranges with its time; the TagFix coming back are scored like the library
// replay (test_real_tiers_tags) and must agree with it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "domains.hpp"
#include "localizer_session.hpp"
#include "tiers_case.hpp"
#include "tiers_scoring.hpp"
#include "uwb/calibrator_node/map_message.hpp"
#include "uwb/dds/convert.hpp"

namespace uwb::real_data {
namespace {

using namespace tiers_case;
namespace msg = uwb_msgs::msg;

constexpr int kDomain = uwb::test::domain::kTiersTagsRealRun;

// The map as uwb_calibrator publishes it.
msg::AnchorMap map_of(const calibration::Result& r) {
  calibrator_node::StoredMap stored;
  stored.calibration_id = 1;
  stored.anchors = r.anchors;
  return calibrator_node::to_message(stored, "net0");
}

// The fixes as a Score of `run`: each update's horizontal error (NaN: no fix came back).
Score score_of(const Run& run, const std::map<FixKey, msg::TagFix>& fixes) {
  Score s;
  for (std::size_t i = 0; i < run.updates.size(); ++i) {
    const TagUpdate& u = run.updates[i];
    const auto it = fixes.find(key_of(u));
    ++s.updates;
    if (it == fixes.end()) {
      s.errors.push_back({i, NAN});
      continue;
    }
    ++s.fixed;
    s.errors.push_back({i, (dds::to_vector(it->second.position()) - u.truth).head<2>().norm()});
  }
  return s;
}

TEST(TiersOverDds, TheTagsAsInTheLibraryReplay) {
  ASSERT_TRUE(maps().product.ok) << maps().product.reason;
  const real_data::Run& run = runs().product;
  LocalizerSession session("tiers_dds", tiers_tags_yaml(tiers(), split(), kDomain), kDomain, "net0");
  // A probe of dimensions + 1 ranges: fixed, but neither the offset tracker nor the anchor offset
  // learner learns from it (they want dimensions + 2), so the run is solved as in the library.
  TagUpdate probe = run.updates.front();
  probe.ranges.resize(3);
  const std::string started = session.start(map_of(maps().product), probe);
  ASSERT_TRUE(started.empty()) << started;
  const std::string replayed = session.replay(run);
  EXPECT_TRUE(replayed.empty()) << replayed;
  EXPECT_EQ(session.stop(), 0);

  const Score dds = score_of(run, session.fixes());
  const Comparison over_dds = compare(run, dds, runs().simple_score, split().tags);
  const Comparison library = compare(run, runs().product_score, runs().simple_score, split().tags);
  print(over_dds, "uwb_localizer");
  EXPECT_EQ(dds.fixed, dds.updates);
  for (std::size_t k = 0; k < over_dds.tags.size(); ++k) {
    const TagFigures& t = over_dds.tags[k];
    // The same library on the same updates; the ranges cross DDS as float.
    EXPECT_NEAR(t.product.mean_m, library.tags[k].product.mean_m, 0.002) << "tag " << t.tag;
    // It reads the gauge map as its shape, as the library replay does: the first updates as there.
    EXPECT_NEAR(t.product.first_mean_m, library.tags[k].product.first_mean_m, 0.002) << "tag " << t.tag;
  }
}

}  // namespace
}  // namespace uwb::real_data
