// The TIERS firmware emulation: the matrix format and the round's behaviour and timing.
#include <cmath>

#include <gtest/gtest.h>

#include "recording_sink.hpp"
#include "uwb/sim/tiers_device.hpp"
#include "uwb/sim/tiers_format.hpp"

namespace uwb::sim {
namespace {

using testing::RecordingSink;

TEST(TiersFormat, CentimetresAsTheFirmwareComputesThem) {
  EXPECT_EQ(tiers_centimetres(0.29), 29);  // 0.29 * 100 = 28.999999999999996
  EXPECT_EQ(tiers_centimetres(8.3574), 835);
  EXPECT_EQ(tiers_centimetres(8.3599), 835);
  EXPECT_EQ(tiers_centimetres(0.0), 0);
  EXPECT_EQ(tiers_centimetres(-0.2), 0);
  EXPECT_EQ(tiers_centimetres(1000.0), 65279);  // never reads as 255,255
}

TEST(TiersFormat, MatrixIsByteExact) {
  RangingRound r;
  r.anchor_ids = {1, 2, 3};
  r.pairs.resize(9);
  r.pairs[0 * 3 + 1] = {true, 8.35, 0.04, 5};
  r.pairs[1 * 3 + 0] = {true, 8.34, 0.03, 5};
  r.pairs[0 * 3 + 2] = {true, 2.56, 0.0, 5};
  // (2,0), (1,2), (2,1) missing
  const std::string expect =
      "0 , 0 , 0 , 0 , 3 , 67 , 0 , 4 , 1 , 0 , 0 , 0 , \r\n "
      "3 , 66 , 0 , 3 , 0 , 0 , 0 , 0 , 255 , 255 , 255 , 255 , \r\n "
      "255 , 255 , 255 , 255 , 255 , 255 , 255 , 255 , 0 , 0 , 0 , 0 , \r\n "
      "\r\n ";
  EXPECT_EQ(format_tiers_matrix(r), expect);
  EXPECT_EQ(format_tiers_rows(r).size(), 3u);
}

TEST(TiersTiming, AboutOneSecondForFourAnchorsAndFiveMeasurements) {
  TiersTiming t;
  EXPECT_NEAR(t.round_seconds(4), 0.99, 0.05);
  // The drone-dataset variant: 50 measurements 100 ms apart, about a minute.
  t.measurements_per_pair = 50;
  t.measurement_interval_s = 0.1;
  EXPECT_NEAR(t.round_seconds(4), 60.8, 1.0);
  // Scales with the number of ordered pairs.
  EXPECT_NEAR(TiersTiming{}.round_seconds(8) / TiersTiming{}.round_seconds(4), 56.0 / 12.0, 1e-9);
}

WorldConfig square_world() {
  WorldConfig c;
  c.area.min = Eigen::Vector3d(-1, -1, 0);
  c.area.max = Eigen::Vector3d(10, 10, 2);
  const Eigen::Vector3d p[4] = {{0, 0, 0.3}, {7.93, 0.21, 0.31}, {8.12, 6.05, 0.28}, {0.13, 5.87, 0.3}};
  for (int i = 0; i < 4; ++i) {
    EntityConfig a;
    a.id = static_cast<uint16_t>(i + 1);
    a.position = p[i];
    c.anchors.push_back(a);
  }
  c.anchor_ranging.sigma = 0.0;
  return c;
}

TEST(TiersDevice, BootLines) {
  World w(square_world());
  RecordingSink a, b;
  TiersDevice initiator(a, w, true, {});
  TiersDevice responder(b, w, false, {});
  initiator.boot(TimePoint{});
  responder.boot(TimePoint{});
  EXPECT_EQ(a.bytes, "Singled Sided Two Way Ranging INIT\r\nWaiting for Start order\r\n");
  EXPECT_EQ(b.bytes, "Singled Sided Two Way Ranging INIT\r\n");
}

TEST(TiersDevice, RoundTakesTheFirmwareTimeAndPrintsTheWorldsRanges) {
  World w(square_world());
  RecordingSink out;
  TiersTiming timing;
  TiersDevice dev(out, w, true, timing);
  const TimePoint t0{};
  dev.boot(t0);
  out.take();
  dev.receive("S", t0);
  ASSERT_TRUE(dev.round_in_progress());
  dev.receive("S", t0 + from_seconds(0.1));  // busy: ignored
  const double T = timing.round_seconds(4);
  // Nothing but handovers before the end.
  for (double t = 0.0; t < T - 0.01; t += 0.01) {
    dev.tick(t0 + from_seconds(t));
  }
  for (const std::string& l : testing::crlf_lines(out.bytes)) {
    EXPECT_EQ(l, "responder becomes initiator and viceversa");
  }
  dev.tick(t0 + from_seconds(T));
  EXPECT_FALSE(dev.round_in_progress());
  EXPECT_EQ(dev.rounds_started(), 1u);
  const std::string all = out.take();
  const std::size_t m = all.find("0 , 0 , 0 , 0 , ");
  ASSERT_NE(m, std::string::npos);
  EXPECT_EQ(testing::crlf_lines(all.substr(0, m)).size(), 4u);  // one handover per anchor
  // Rebuild the expected matrix from the true distances (zero noise, cm truncation).
  RangingRound expect;
  expect.anchor_ids = {1, 2, 3, 4};
  expect.pairs.resize(16);
  for (std::size_t i = 0; i < 4; ++i) {
    for (std::size_t j = 0; j < 4; ++j) {
      if (i != j) expect.pairs[i * 4 + j] = {true, std::floor(w.true_anchor_distance(i, j) * 100) / 100, 0.0, 5};
    }
  }
  EXPECT_EQ(all.substr(m), format_tiers_matrix(expect) + "Waiting for Start order\r\n");
  // Ready for the next one.
  dev.receive("S", t0 + from_seconds(T + 0.1));
  EXPECT_TRUE(dev.round_in_progress());
}

TEST(TiersDevice, RespondersIgnoreStart) {
  World w(square_world());
  RecordingSink out;
  TiersDevice dev(out, w, false, {});
  dev.boot(TimePoint{});
  out.take();
  dev.receive("SSS", TimePoint{});
  EXPECT_FALSE(dev.round_in_progress());
  EXPECT_FALSE(dev.next_deadline().has_value());
  EXPECT_EQ(out.bytes, "");
}

TEST(TiersDevice, RebootAbandonsARound) {
  World w(square_world());
  RecordingSink out;
  TiersDevice dev(out, w, true, {});
  dev.boot(TimePoint{});
  dev.receive("S", TimePoint{});
  dev.boot(TimePoint{} + from_seconds(0.2));
  EXPECT_FALSE(dev.round_in_progress());
}

}  // namespace
}  // namespace uwb::sim
