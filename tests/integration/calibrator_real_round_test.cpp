// The real uwb_calibrator process on a real round: the TIERS recording's round (7 DW1000 nodes,
// tests/data/real/tiers_case4_test1) published on /uwb/ranges as a bridge would. The deployment
// file is the data set's own, with the calibrator's defaults for what it leaves out: the map comes
// back within the library's accuracy on it, and every anchor carries its estimated range offset.
#include <chrono>
#include <sstream>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "calibrator_harness.hpp"
#include "domains.hpp"
#include "process.hpp"
#include "tiers_data.hpp"
#include "uwb/dds/convert.hpp"
#include "uwb/dds/stamp.hpp"

namespace {
using namespace std::chrono_literals;
namespace msg = uwb_msgs::msg;
using uwb::test::eventually;

const std::string kDir = std::string(UWB_REAL_DATA_DIR) + "/tiers_case4_test1";

// The data set's deploy.yaml, on the test's domain. It says estimate_bias: false (written before
// the range model); the test takes it out so that the calibrator's default (true) applies.
std::string deployment(int domain) {
  YAML::Node d = YAML::LoadFile(kDir + "/deploy.yaml");
  d["domain_id"] = domain;
  d["calibrator"].remove("estimate_bias");
  std::ostringstream out;
  out << d;
  return out.str();
}

msg::RangeArray as_message(const std::vector<uwb::calibration::PairRange>& round, const std::string& network) {
  msg::RangeArray ra;
  ra.header(uwb::dds::make_header(network));
  ra.round(1);
  for (const auto& p : round) {
    msg::Range r;
    r.stamp(ra.header().stamp());
    r.initiator(p.from);
    r.responder(p.to);
    r.kind(msg::Range_Constants::KIND_ANCHOR_ANCHOR);
    r.distance(static_cast<float>(p.distance_m));
    r.stddev(static_cast<float>(p.stddev_m));
    r.samples(static_cast<uint16_t>(p.samples));
    ra.ranges().push_back(r);
  }
  return ra;
}

std::vector<uwb::calibration::AnchorEstimate> from_message(const msg::AnchorMap& m) {
  std::vector<uwb::calibration::AnchorEstimate> out;
  for (const auto& a : m.anchors()) {
    uwb::calibration::AnchorEstimate e;
    e.id = a.id();
    e.position = uwb::dds::to_vector(a.position());
    out.push_back(e);
  }
  return out;
}

TEST(CalibratorRealRound, TiersRoundGivesAMapWithEveryAnchorsRangeOffset) {
  const int domain = uwb::test::domain::kCalibratorRealRound;
  const auto set = uwb::real_data::load_tiers(kDir);
  uwb::test::TempDir dir("cal_real");
  uwb::test::CalibratorHarness h(domain, "calibrator_real_round_test", "net0");
  uwb::test::Process cal("uwb_calibrator", {"--config", dir.write("d.yaml", deployment(domain))},
                         dir.file("cal.log"), {{"ROS_DOMAIN_ID", std::to_string(domain)}});
  ASSERT_TRUE(eventually([&] { return h.connected(); }, 10s)) << cal.output();
  ASSERT_TRUE(h.rounds.publish(as_message(set.round, "net0")));
  ASSERT_TRUE(eventually([&] { return h.map_count() > 0; }, 10s)) << cal.output();
  const msg::AnchorMap m = h.last_map();
  ASSERT_EQ(m.anchors().size(), set.anchors.size());
  for (const auto& a : m.anchors()) {
    EXPECT_GT(a.range_offset(), 0.05) << a.id();  // the nodes read long by +0.13..+0.27 m each
    EXPECT_LT(a.range_offset(), 0.4) << a.id();
    EXPECT_GT(a.range_offset_variance(), 0.0) << a.id();
  }
  const double error = uwb::real_data::rigid_error_2d(from_message(m), set.truth);
  std::printf("uwb_calibrator on the TIERS round: mean anchor error %.3f m after the best rigid alignment\n", error);
  EXPECT_LT(error, 0.135);
}

}  // namespace
