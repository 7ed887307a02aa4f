// What crosses the wire: the calibrator and the test's bridge and operator participants run the
// udp_only profile (so the traffic goes over loopback UDP, not shared memory) while tcpdump records
// the domain's ports on lo. The round's range values (their float32 little-endian bytes) and the
// network name (header.frame_id) must not appear in the capture with security on; with security
// off, the same run must show them (the control that proves the search can fail). Both runs must
// deliver the data (a map comes back), so absence is not just silence. Needs root (SKIP otherwise).
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <thread>

#include <gtest/gtest.h>

#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>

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
namespace sec = uwb::test::security;
using uwb::test::eventually;

std::string find_tcpdump() {
  for (const char* p : {"/usr/bin/tcpdump", "/usr/sbin/tcpdump", "/sbin/tcpdump"})
    if (::access(p, X_OK) == 0) return p;
  return "";
}

std::string bytes_of(float f) {
  std::string b(sizeof f, '\0');
  std::memcpy(b.data(), &f, sizeof f);  // the machine is little-endian, as CDR here is
  return b;
}

struct Capture {
  std::string pcap;
  size_t distances_found = 0;  // of the round's ranges
  size_t distances = 0;
  bool network_found = false;
  size_t maps = 0;
  size_t bytes = 0;  // of the capture file
};

// One run: calibrator process, bridge publishes rounds, operator waits for the maps.
Capture run_captured(int domain, bool secure, const std::string& tcpdump, const uwb::test::TempDir& dir) {
  Capture c;
  const std::string file = dir.write(
      "d.yaml", sec::deployment_yaml(domain, secure ? sec::keys_section(sec::keys_dir()) : "",
                                     "participant_profile: udp_only\n"));
  // RTPS ports of a domain: 7400 + 250 * domain and the next 249 (discovery and user traffic).
  const int base = 7400 + 250 * domain;
  c.pcap = dir.file("lo.pcap");
  // --immediate-mode: packets reach the file as they come, not in blocks handed over once a second
  // (a block still pending at SIGINT is lost).
  uwb::test::Process dump(tcpdump, {"-i", "lo", "--immediate-mode", "-U", "-n", "-w", c.pcap, "udp", "portrange",
                                    std::to_string(base) + "-" + std::to_string(base + 249)},
                          dir.file("tcpdump.log"));
  EXPECT_TRUE(eventually([&] { return dump.output().find("listening on") != std::string::npos; }, 10s))
      << dump.output();

  const std::map<std::string, std::string> env{{"ROS_DOMAIN_ID", std::to_string(domain)}};
  uwb::test::Process cal("uwb_calibrator", {"--config", file}, dir.file("cal.log"), env);
  {
    uwb::dds::Participant bridge(sec::options_of(file, "uwb_bridge"));
    uwb::dds::Participant op(sec::options_of(file, "uwb_ctl"));
    uwb::dds::Writer<msg::RangeArrayPubSubType> ranges(bridge, uwb::dds::kRanges);
    sec::Observed<msg::AnchorMap> maps;
    uwb::dds::Reader<msg::AnchorMapPubSubType> map_reader(op, uwb::dds::kAnchors,
                                                           [&](const msg::AnchorMap& m) { maps.add(m); });
    EXPECT_TRUE(eventually([&] { return ranges.matched_readers() > 0 && map_reader.matched_writers() > 0; }, 40s))
        << cal.output();
    for (uint32_t round = 1; round <= 3; ++round) {
      const size_t before = maps.size();
      EXPECT_TRUE(ranges.publish(sec::round_of(round)));
      EXPECT_TRUE(eventually([&] { return maps.size() > before; }, 10s)) << cal.output();
    }
    c.maps = maps.size();
  }
  cal.stop();
  std::this_thread::sleep_for(1s);
  dump.signal(SIGINT);
  EXPECT_TRUE(dump.wait(5s).has_value()) << dump.output();

  std::ifstream in(c.pcap, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_GT(bytes.size(), 10000u) << "hardly any traffic captured: " << dump.output();
  for (uint32_t round = 1; round <= 3; ++round) {
    const auto sent = sec::round_of(round);  // held: ranges() refers into it
    for (const auto& r : sent.ranges()) {
      ++c.distances;
      if (bytes.find(bytes_of(r.distance())) != std::string::npos) ++c.distances_found;
    }
  }
  c.network_found = bytes.find(sec::kNetwork) != std::string::npos;
  c.bytes = bytes.size();
  std::cout << (secure ? "security on" : "security off") << ": " << c.bytes << " bytes captured, "
            << c.distances_found << " of " << c.distances << " range values and "
            << (c.network_found ? "the" : "no") << " frame_id in plaintext\n";
  return c;
}

class SecureCapture : public ::testing::Test {
 protected:
  void SetUp() override {
    if (::geteuid() != 0) GTEST_SKIP() << "capturing on lo needs root";
    tcpdump_ = find_tcpdump();
    if (tcpdump_.empty()) GTEST_SKIP() << "tcpdump is not installed (scripts/setup.sh installs it)";
  }
  std::string tcpdump_;
};

TEST_F(SecureCapture, EncryptedTrafficCarriesNoPlaintextRanges) {
  uwb::test::TempDir dir("sec_capture_on");
  const Capture c = run_captured(uwb::test::domain::kSecurityCaptureOn, true, tcpdump_, dir);
  EXPECT_EQ(c.maps, 3u) << "the calibrator must still answer every round";
  EXPECT_EQ(c.distances_found, 0u) << "of " << c.distances << " range values, found in plaintext in " << c.pcap;
  EXPECT_FALSE(c.network_found) << "the frame_id '" << sec::kNetwork << "' is readable in the capture";
}

TEST_F(SecureCapture, ControlPlaintextRangesAreVisibleWithoutSecurity) {
  uwb::test::TempDir dir("sec_capture_off");
  const Capture c = run_captured(uwb::test::domain::kSecurityCaptureOff, false, tcpdump_, dir);
  EXPECT_EQ(c.maps, 3u);
  EXPECT_EQ(c.distances_found, c.distances) << "without security every range value is on the wire";
  EXPECT_TRUE(c.network_found);
}

}  // namespace
