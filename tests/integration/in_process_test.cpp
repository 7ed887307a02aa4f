// Several nodes in one process share one participant: bridge, calibrator and localizer on a single
// DomainParticipant give the same maps and fixes as the three-process deployment of the same
// seeded, noise-free scenario.
#include <cmath>
#include <mutex>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/TagFixPubSubTypes.h>

#include "domains.hpp"
#include "process.hpp"
#include "uwb/bridge_node/bridge_node.hpp"
#include "uwb/calibrator_node/calibrator_node.hpp"
#include "uwb/config/deployment.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/localizer_node/localizer_node.hpp"

namespace {
using namespace std::chrono_literals;
namespace msg = uwb_msgs::msg;
using uwb::test::eventually;

std::string deployment(int domain, const uwb::test::TempDir& dir) {
  return "domain_id: " + std::to_string(domain) + R"(
network: inproc
anchors:
  - {id: 1, height: 0.3}
  - {id: 2, height: 0.3}
  - {id: 3, height: 0.3}
  - {id: 4, height: 0.3}
calibrator: {dimensions: 2, period_s: 30}
localizer: {dimensions: 2, tag_height: 1.0}
devices:
  - {port: )" + dir.file("anchor1") + R"(, protocol: tiers-autocal, role: anchor, id: 1}
  - {port: )" + dir.file("tag1") + R"(, protocol: pans-tlv, role: tag, id: 0x1A01}
sim:
  seed: 11
  step_s: 0.5
  steps: 0
  ground_truth: )" + dir.file("truth.csv") + R"(
  anchors:
    - {id: 1, position: [0, 0, 0.3], motion: static}
    - {id: 2, position: [9, 0, 0.3], motion: static}
    - {id: 3, position: [8, 7, 0.3], motion: static}
    - {id: 4, position: [-1, 6, 0.3], motion: static}
  tags:
    - {id: 0x1A01, position: [3, 2.5, 1.0], motion: static}
  ranging:
    anchors: {sigma: 0.0, quantum: 0.01}
    tags: {sigma: 0.0, quantum: 0.001}
)";
}

struct Outcome {
  std::mutex mutex;
  std::vector<msg::AnchorMap> maps;
  std::vector<msg::TagFix> fixes;
  size_t fix_count() {
    std::lock_guard<std::mutex> l(mutex);
    return fixes.size();
  }
};

// Collects the first map and 10 fixes made with it on `participant`.
void observe(uwb::dds::Participant& participant, Outcome& out, const std::function<std::string()>& logs) {
  uwb::dds::Reader<msg::AnchorMapPubSubType> maps(participant, uwb::dds::kAnchors, [&](const msg::AnchorMap& m) {
    std::lock_guard<std::mutex> l(out.mutex);
    out.maps.push_back(m);
  });
  uwb::dds::Reader<msg::TagFixPubSubType> fixes(participant, uwb::dds::kTags, [&](const msg::TagFix& f) {
    std::lock_guard<std::mutex> l(out.mutex);
    if (f.calibration_id() == 1) out.fixes.push_back(f);
  });
  ASSERT_TRUE(eventually([&] { return out.fix_count() >= 10; }, 20s)) << logs();
}

uwb::dds::ParticipantOptions options(int domain, const char* name) {
  uwb::dds::ParticipantOptions o;
  o.domain_id = domain;
  o.name = name;
  return o;
}

void expect_same(Outcome& a, Outcome& b) {
  std::lock_guard<std::mutex> la(a.mutex), lb(b.mutex);
  ASSERT_FALSE(a.maps.empty());
  ASSERT_FALSE(b.maps.empty());
  const auto& ma = a.maps.front();
  const auto& mb = b.maps.front();
  EXPECT_EQ(ma.calibration_id(), mb.calibration_id());
  ASSERT_EQ(ma.anchors().size(), mb.anchors().size());
  for (size_t i = 0; i < ma.anchors().size(); ++i) {
    EXPECT_NEAR(ma.anchors()[i].position().x(), mb.anchors()[i].position().x(), 1e-9);
    EXPECT_NEAR(ma.anchors()[i].position().y(), mb.anchors()[i].position().y(), 1e-9);
  }
  for (size_t i = 0; i < 10; ++i) {
    EXPECT_NEAR(a.fixes[i].position().x(), b.fixes[i].position().x(), 1e-6);
    EXPECT_NEAR(a.fixes[i].position().y(), b.fixes[i].position().y(), 1e-6);
  }
}

TEST(InProcess, OneParticipantGivesTheSameMapsAndFixesAsThreeProcesses) {
  Outcome in_process, three_process;
  {
    const int domain = uwb::test::domain::kInProcess;
    uwb::test::TempDir dir("inproc");
    const auto cfg = dir.write("d.yaml", deployment(domain, dir));
    uwb::test::Process sim("uwb_sim", {"--config", cfg}, dir.file("sim.log"), {{"ROS_DOMAIN_ID", std::to_string(domain)}});
    ASSERT_TRUE(eventually([&] { return std::filesystem::exists(dir.file("tag1")); }, 5s)) << sim.output();
    const auto d = uwb::config::load_deployment(cfg);
    uwb::dds::Participant shared(options(domain, "in_process"));
    uwb::bridge_node::BridgeNode bridge(shared, d);
    uwb::calibrator_node::CalibratorNode calibrator(shared, d);
    uwb::localizer_node::LocalizerNode localizer(shared, d);
    observe(shared, in_process, [&] { return sim.output(); });
  }
  {
    const int domain = uwb::test::domain::kThreeProcess;
    uwb::test::TempDir dir("threeproc");
    const auto cfg = dir.write("d.yaml", deployment(domain, dir));
    const std::map<std::string, std::string> env{{"ROS_DOMAIN_ID", std::to_string(domain)}};
    uwb::test::Process sim("uwb_sim", {"--config", cfg}, dir.file("sim.log"), env);
    ASSERT_TRUE(eventually([&] { return std::filesystem::exists(dir.file("tag1")); }, 5s)) << sim.output();
    uwb::test::Process bridge("uwb_bridge", {"--config", cfg}, dir.file("bridge.log"), env);
    uwb::test::Process calibrator("uwb_calibrator", {"--config", cfg}, dir.file("cal.log"), env);
    uwb::test::Process localizer("uwb_localizer", {"--config", cfg}, dir.file("loc.log"), env);
    uwb::dds::Participant observer(options(domain, "observer"));
    observe(observer, three_process,
            [&] { return bridge.output() + calibrator.output() + localizer.output(); });
  }
  expect_same(in_process, three_process);
}

}  // namespace
