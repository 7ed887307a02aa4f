// The cause a FAILED "no ranges within N s" names: what the origin anchor's bridge last reported.
#include "uwb/calibrator_node/origin_device_watch.hpp"

#include <gtest/gtest.h>

namespace uwb::calibrator_node {
namespace {

using Clock = OriginDeviceWatch::Clock;
const Clock::time_point t0{};

OriginDeviceWatch::Values origin(const std::string& connected, const std::string& last_start) {
  return {{"origin", "true"}, {"connected", connected}, {"last_start", last_start}, {"port", "/dev/ttyACM0"}};
}

TEST(OriginDeviceWatch, NamesTheUnpluggedDevice) {
  OriginDeviceWatch w;
  EXPECT_EQ(w.cause(t0), "no bridge has reported the origin anchor's device on /diagnostics (is its uwb_bridge "
                         "running?)");
  w.on_status(0, "streaming", "/dev/ttyACM4", {{"origin", "false"}, {"connected", "true"}}, t0);  // a tag
  EXPECT_EQ(w.cause(t0).rfind("no bridge has reported", 0), 0u);
  w.on_status(2, "missing: /dev/ttyACM0: No such file or directory", "/dev/ttyACM0",
              origin("false", "request 7: held"), t0);
  EXPECT_EQ(w.cause(t0 + std::chrono::seconds(1)),
            "the origin anchor's bridge reports its device /dev/ttyACM0 not connected (missing: /dev/ttyACM0: No "
            "such file or directory); last START: request 7: held");
}

TEST(OriginDeviceWatch, AConnectedDeviceGivesItsStateAndAnOldReportIsCalledOld) {
  OriginDeviceWatch w;
  w.on_status(0, "waiting for round", "/dev/ttyACM0", origin("true", "request 9: written"), t0);
  EXPECT_EQ(w.cause(t0), "the origin anchor's bridge reports its device /dev/ttyACM0 waiting for round; last "
                         "START: request 9: written");
  EXPECT_EQ(w.cause(t0 + std::chrono::seconds(10)),
            "the origin anchor's bridge has not reported for 10 s (is its uwb_bridge running?); it last said its "
            "device /dev/ttyACM0 was waiting for round");
}

}  // namespace
}  // namespace uwb::calibrator_node
