// With DDS Security on, what must be refused is refused, and the calibrator never acts on it:
// - an unauthenticated participant (no security) matches nothing, sees none of the calibrator's
//   data, and its START, fake AnchorMap and round change nothing;
// - the localizer's own identity cannot create a CalibrationCommand writer at all;
// - the localizer's key with forged permissions (signed by a CA of its own) that grant commands
//   is not matched by the calibrator, so its START changes nothing.
// Each ends with the operator's START as the control: the same observation sees it at once.
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationCommandPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationStatusPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>
#include <uwb_msgs/msg/TagFixPubSubTypes.h>

#include "domains.hpp"
#include "observed.hpp"
#include "process.hpp"
#include "security_keys.hpp"
#include "security_messages.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/writer.hpp"

namespace {
using namespace std::chrono_literals;
namespace msg = uwb_msgs::msg;
namespace st = msg::CalibrationStatus_Constants;
namespace sec = uwb::test::security;
using uwb::test::eventually;

// The operator's view of the calibrator: every status transition and every map.
struct Observer {
  explicit Observer(const std::string& file)
      : participant(sec::options_of(file, "uwb_ctl")),
        commands(participant, uwb::dds::kCalibrationCommand),
        status_reader(participant, uwb::dds::kCalibrationStatusLog,
                      [this](const msg::CalibrationStatus& s) { statuses.add(s); }),
        map_reader(participant, uwb::dds::kAnchors, [this](const msg::AnchorMap& m) { maps.add(m); }),
        fix_reader(participant, uwb::dds::kTags, [this](const msg::TagFix& f) { fixes.add(f); }) {}

  bool saw_request(uint32_t request) const {
    return statuses.any([&](const msg::CalibrationStatus& s) { return s.request_id() == request; });
  }
  bool measuring(uint32_t request) const {
    return statuses.any([&](const msg::CalibrationStatus& s) {
      return s.request_id() == request && s.state() == st::MEASURING;
    });
  }
  bool only_idle() const {
    for (const auto& s : statuses.snapshot())
      if (s.state() != st::IDLE) return false;
    return true;
  }

  uwb::dds::Participant participant;
  uwb::dds::Writer<msg::CalibrationCommandPubSubType> commands;
  sec::Observed<msg::CalibrationStatus> statuses;
  sec::Observed<msg::AnchorMap> maps;
  sec::Observed<msg::TagFix> fixes;
  uwb::dds::Reader<msg::CalibrationStatusPubSubType> status_reader;
  uwb::dds::Reader<msg::AnchorMapPubSubType> map_reader;
  uwb::dds::Reader<msg::TagFixPubSubType> fix_reader;
};

std::map<std::string, std::string> env(int domain) { return {{"ROS_DOMAIN_ID", std::to_string(domain)}}; }

msg::AnchorMap fake_map() {
  msg::AnchorMap m;
  m.header(uwb::dds::make_header(sec::kNetwork));
  m.calibration_id(999999);
  m.request_id(0);
  for (uint16_t id = 1; id <= 4; ++id) {
    msg::Anchor a;
    a.id(id);
    a.position().x(100.0 * id);
    m.anchors().push_back(a);
  }
  return m;
}

// Sleeps in steps, giving the refused traffic time to arrive if it could.
void for_a_while(std::chrono::milliseconds total, const std::function<void()>& each_step) {
  const auto until = std::chrono::steady_clock::now() + total;
  while (std::chrono::steady_clock::now() < until) {
    each_step();
    std::this_thread::sleep_for(200ms);
  }
}

TEST(SecureRefusal, UnauthenticatedParticipantSeesNothingAndChangesNothing) {
  const int domain = uwb::test::domain::kSecurityUnauthenticated;
  uwb::test::TempDir dir("sec_unauth");
  const std::string file = dir.write("d.yaml", sec::deployment_yaml(domain, sec::keys_section(sec::keys_dir())));
  uwb::test::Process cal("uwb_calibrator", {"--config", file}, dir.file("cal.log"), env(domain));
  uwb::test::Process loc("uwb_localizer", {"--config", file}, dir.file("loc.log"), env(domain));
  Observer observer(file);

  uwb::dds::Participant outsider(sec::unauthenticated(domain, "outsider"));
  uwb::dds::Writer<msg::CalibrationCommandPubSubType> commands(outsider, uwb::dds::kCalibrationCommand);
  uwb::dds::Writer<msg::AnchorMapPubSubType> maps(outsider, uwb::dds::kAnchors);
  uwb::dds::Writer<msg::RangeArrayPubSubType> ranges(outsider, uwb::dds::kRanges);
  // The calibrator's status is there to be seen (transient local IDLE). (No map reader here: it
  // would match the outsider's own fake-map writer.)
  sec::Observed<msg::CalibrationStatus> seen_status;
  uwb::dds::Reader<msg::CalibrationStatusPubSubType> status_reader(
      outsider, uwb::dds::kCalibrationStatusLog, [&](const msg::CalibrationStatus& s) { seen_status.add(s); });

  // The rightful side is up: the observer has the calibrator's IDLE status and the localizer.
  ASSERT_TRUE(eventually([&] { return observer.statuses.size() > 0 && observer.fix_reader.matched_writers() > 0; }, 40s))
      << cal.output() << loc.output();
  for_a_while(4s, [&] {
    commands.publish(sec::start_command(77));
    maps.publish(fake_map());
    ranges.publish(sec::round_of(5));
    ranges.publish(sec::tag_ranges(0x1A01, {3.0, 3.0, 0.0}));
  });

  EXPECT_EQ(commands.matched_readers(), 0);
  EXPECT_EQ(maps.matched_readers(), 0);
  EXPECT_EQ(ranges.matched_readers(), 0);
  EXPECT_EQ(status_reader.matched_writers(), 0);
  EXPECT_EQ(seen_status.size(), 0u) << "the calibrator's (transient local) status reached an outsider";
  EXPECT_EQ(status_reader.received(), 0u);
  EXPECT_FALSE(observer.saw_request(77)) << "the calibrator acted on an unauthenticated START";
  EXPECT_TRUE(observer.only_idle()) << "the unauthenticated round or START moved the calibrator";
  EXPECT_EQ(observer.maps.size(), 0u) << "a map (fake or from the outsider's round) reached the operator";
  EXPECT_EQ(observer.fixes.size(), 0u) << "the localizer fixed a tag from unauthenticated ranges or map";

  // Control: the operator's START is seen by the same observation within seconds.
  ASSERT_TRUE(eventually([&] { return observer.commands.matched_readers() > 0; }, 20s));
  observer.commands.publish(sec::start_command(78));
  EXPECT_TRUE(eventually([&] { return observer.measuring(78); }, 10s)) << cal.output();
}

// The localizer's permissions.xml with every rt/uwb/* topic granted, signed by `ca_dir`'s CA.
std::string forge_permissions(const std::string& legit_keys, const std::string& ca_dir, const uwb::test::TempDir& dir) {
  std::ifstream in(legit_keys + "/localizer/permissions.xml");
  std::stringstream ss;
  ss << in.rdbuf();
  // Every one-line <publish>...</publish> (make_security.sh writes each rule on one line).
  std::string forged = ss.str();
  const std::string open = "<publish>", close = "</publish>", all = "<publish><topics><topic>rt/uwb/*</topic></topics></publish>";
  for (size_t at = forged.find(open); at != std::string::npos; at = forged.find(open, at + all.size())) {
    const size_t end = forged.find(close, at);
    if (end == std::string::npos || forged.find('\n', at) < end) break;
    forged.replace(at, end + close.size() - at, all);
  }
  EXPECT_NE(forged, ss.str()) << "the localizer's permissions have no <publish> to forge";
  const std::string xml = dir.write("forged.xml", forged);
  const std::string p7s = dir.file("forged.p7s");
  const auto [status, out] = uwb::test::run(
      "/usr/bin/openssl", {"smime", "-sign", "-text", "-in", xml, "-out", p7s, "-signer", ca_dir + "/ca.cert.pem",
                           "-inkey", ca_dir + "/ca.key.pem"});
  EXPECT_EQ(status, 0) << out;
  return p7s;
}

TEST(SecureRefusal, LocalizerIdentityCannotCommandTheCalibrator) {
  const int domain = uwb::test::domain::kSecurityLocalizerCommand;
  uwb::test::TempDir dir("sec_loccmd");
  const std::string keys = sec::keys_dir();
  const std::string file = dir.write("d.yaml", sec::deployment_yaml(domain, sec::keys_section(keys)));
  uwb::test::Process cal("uwb_calibrator", {"--config", file}, dir.file("cal.log"), env(domain));
  Observer observer(file);
  ASSERT_TRUE(eventually([&] { return observer.statuses.size() > 0 && observer.commands.matched_readers() > 0; }, 40s))
      << cal.output();

  // 1. Its own permissions: Fast DDS refuses to create the writer (access control, locally).
  {
    uwb::dds::Participant localizer(sec::options_of(file, "uwb_localizer"));
    uwb::dds::Writer<msg::TagFixPubSubType> allowed(localizer, uwb::dds::kTags);  // its rightful topic
    EXPECT_THROW(uwb::dds::Writer<msg::CalibrationCommandPubSubType>(localizer, uwb::dds::kCalibrationCommand),
                 std::runtime_error);
    EXPECT_THROW(uwb::dds::Writer<msg::AnchorMapPubSubType>(localizer, uwb::dds::kAnchors), std::runtime_error);
  }

  // 2. Forged permissions granting commands, signed by a CA the attacker made (and trusts itself,
  //    with the governance re-signed by it too): the writer exists, but the calibrator does not
  //    accept the participant's permissions, so nothing matches.
  {
    uwb::dds::ParticipantOptions o = sec::options_of(file, "uwb_localizer");
    o.security->permissions_ca = sec::rogue_keys_dir() + "/ca.cert.pem";
    o.security->governance = sec::rogue_keys_dir() + "/governance.p7s";
    o.security->identity.permissions = forge_permissions(keys, sec::rogue_keys_dir(), dir);
    uwb::dds::Participant forged(o);
    uwb::dds::Writer<msg::CalibrationCommandPubSubType> commands(forged, uwb::dds::kCalibrationCommand);
    for_a_while(5s, [&] { commands.publish(sec::start_command(91)); });
    EXPECT_EQ(commands.matched_readers(), 0) << "a participant with forged permissions matched";
  }
  EXPECT_FALSE(observer.saw_request(91)) << "the calibrator acted on the localizer's START";
  EXPECT_TRUE(observer.only_idle());

  // Control: the operator's START moves the calibrator at once.
  observer.commands.publish(sec::start_command(92));
  EXPECT_TRUE(eventually([&] { return observer.measuring(92); }, 10s)) << cal.output();
}

}  // namespace
