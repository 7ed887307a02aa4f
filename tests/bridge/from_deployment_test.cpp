#include "uwb/bridge/from_deployment.hpp"

#include <gtest/gtest.h>

namespace uwb::bridge {
namespace {

TEST(FromDeployment, MapsEveryDeviceEntry) {
  const std::string yaml = R"(
anchors:
  - id: 10
  - id: 20
  - id: 30
calibrator:
  round_timeout_s: 4.5
devices:
  - port: /tmp/uwb/a0
    protocol: tiers-autocal
    role: anchor
    id: 10
    range_offset: -0.36
  - port: /tmp/uwb/t0
    baud: 921600
    protocol: pans-shell
    role: tag
    id: 0x1A2B
    range_scale: 1.01
  - port: /tmp/uwb/t1
    protocol: pans-tlv
    role: tag
    id: 7
)";
  const config::Deployment d = config::parse_deployment(yaml, "test.yaml", "/tmp");
  const auto all = device_settings(d);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].port, "/tmp/uwb/a0");
  EXPECT_EQ(all[0].protocol, Protocol::TiersAutocal);
  EXPECT_EQ(all[0].role, DeviceRole::Anchor);
  EXPECT_EQ(all[0].anchor_ids, (std::vector<uint16_t>{10, 20, 30}));
  EXPECT_DOUBLE_EQ(all[0].correction.offset, -0.36);
  EXPECT_EQ(all[0].round_timeout, std::chrono::milliseconds(4500));
  EXPECT_EQ(all[1].baud, 921600);
  EXPECT_EQ(all[1].protocol, Protocol::PansShell);
  EXPECT_EQ(all[1].role, DeviceRole::Tag);
  EXPECT_EQ(all[1].id, 0x1A2B);
  EXPECT_DOUBLE_EQ(all[1].correction.scale, 1.01);
  EXPECT_EQ(all[2].protocol, Protocol::PansTlv);
  for (const auto& s : all) EXPECT_NO_THROW(make_runner(s));
  EXPECT_TRUE(is_round_initiator(all[0]));  // the device of the first anchor
  EXPECT_FALSE(is_round_initiator(all[1]));
  auto other = all[0];
  other.id = 20;
  EXPECT_FALSE(is_round_initiator(other));
}

}  // namespace
}  // namespace uwb::bridge
