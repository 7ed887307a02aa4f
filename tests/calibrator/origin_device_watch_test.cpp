// The cause a FAILED "no ranges within N s" names: what the origin anchor's bridge last reported.
#include "uwb/calibrator_node/origin_device_watch.hpp"

#include <gtest/gtest.h>

namespace uwb::calibrator_node {
namespace {

using Clock = OriginDeviceWatch::Clock;
const Clock::time_point t0{};

dds::Diagnostic report(uint8_t level, const std::string& message, const std::string& port,
                       std::vector<std::pair<std::string, std::string>> values) {
  dds::Diagnostic d;
  d.level = level;
  d.name = "uwb_bridge: net0";
  d.message = message;
  d.hardware_id = port;
  d.values = std::move(values);
  return d;
}

dds::Diagnostic origin(uint8_t level, const std::string& message, const std::string& connected,
                       const std::string& last_start) {
  return report(level, message, "/dev/ttyACM0",
                {{"port", "/dev/ttyACM0"}, {"origin", "true"}, {"connected", connected}, {"last_start", last_start}});
}

TEST(OriginDeviceWatch, NamesTheUnpluggedDevice) {
  OriginDeviceWatch w;
  EXPECT_EQ(w.cause(t0), "no bridge has reported the origin anchor's device on /diagnostics (is its uwb_bridge "
                         "running?)");
  w.on_status(report(0, "streaming", "/dev/ttyACM4", {{"origin", "false"}, {"connected", "true"}}), t0);  // a tag
  EXPECT_EQ(w.cause(t0).rfind("no bridge has reported", 0), 0u);
  w.on_status(origin(2, "missing: /dev/ttyACM0: No such file or directory", "false", "request 7: held"), t0);
  EXPECT_EQ(w.cause(t0 + std::chrono::seconds(1)),
            "the origin anchor's bridge reports its device /dev/ttyACM0 not connected (missing: /dev/ttyACM0: No "
            "such file or directory); last START: request 7: held");
}

TEST(OriginDeviceWatch, AConnectedDeviceGivesItsStateAndAnOldReportIsCalledOld) {
  OriginDeviceWatch w;
  w.on_status(origin(0, "waiting for round", "true", "request 9: written"), t0);
  EXPECT_EQ(w.cause(t0), "the origin anchor's bridge reports its device /dev/ttyACM0 waiting for round; last "
                         "START: request 9: written");
  EXPECT_EQ(w.cause(t0 + std::chrono::seconds(10)),
            "the origin anchor's bridge has not reported for 10 s (is its uwb_bridge running?); it last said its "
            "device /dev/ttyACM0 was waiting for round");
}

}  // namespace
}  // namespace uwb::calibrator_node
