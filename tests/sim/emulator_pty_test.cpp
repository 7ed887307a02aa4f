// The emulator over real pseudo-terminals: each protocol spoken from the host side with plain
// termios, and the unplug/replug fault.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "serial_client.hpp"
#include "uwb/sim/emulator.hpp"
#include "uwb/sim/scenario.hpp"
#include "uwb/sim/tiers_format.hpp"

namespace uwb::sim {
namespace {

namespace fs = std::filesystem;
using testing::eventually;
using testing::SerialClient;

const char* kConfig = R"(
anchors: [{id: 1}, {id: 2}, {id: 3}, {id: 4}]
calibrator: {measurements_per_pair: 5}
devices:
  - {port: ports/anchor1, protocol: tiers-autocal, role: anchor, id: 1}
  - {port: ports/anchor2, protocol: tiers-autocal, role: anchor, id: 2}
  - {port: ports/tag1, protocol: pans-shell, role: tag, id: 0x1A01}
  - {port: ports/tag2, protocol: pans-tlv, role: tag, id: 0x1A02}
sim:
  seed: 3
  step_s: 0.5
  anchors:
    - {id: 1, position: [0.0, 0.0, 0.3]}
    - {id: 2, position: [7.93, 0.21, 0.31]}
    - {id: 3, position: [8.12, 6.05, 0.28]}
    - {id: 4, position: [0.13, 5.87, 0.3]}
  tags:
    - {id: 0x1A01, position: [2.5, 2.0, 1.0]}
    - {id: 0x1A02, position: [5.0, 4.0, 1.2]}
  ranging:
    anchors: {sigma: 0.0, quantum: 0.01}
    tags: {sigma: 0.0, quantum: 0.001}
)";

class EmulatorPty : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("uwb_sim_pty_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "deployment.yaml") << kConfig;
  }
  void TearDown() override {
    stop();
    fs::remove_all(dir_);
  }
  void start(EmulatorOptions options = {}) {
    scenario_ = load_scenario(dir_ / "deployment.yaml");
    emulator_ = std::make_unique<Emulator>(scenario_, options);
    emulator_->open();
    thread_ = std::thread([this] { emulator_->run(); });
  }
  void stop() {
    if (!emulator_) return;
    emulator_->stop();
    if (thread_.joinable()) thread_.join();
    for (const auto& d : scenario_.deployment.devices) EXPECT_FALSE(fs::exists(fs::symlink_status(d.port))) << d.port;
    emulator_.reset();
  }
  std::string port(const std::string& name) const { return (dir_ / "ports" / name).string(); }

  fs::path dir_;
  Scenario scenario_;
  std::unique_ptr<Emulator> emulator_;
  std::thread thread_;
};

// Parses the matrix text into n x n (mean cm, sd cm); -1 for 255,255.
std::vector<std::pair<int, int>> parse_matrix(const std::string& text, std::size_t n) {
  std::vector<std::pair<int, int>> cells;
  std::istringstream in(text);
  std::vector<int> v;
  std::string tok;
  while (in >> tok) {
    if (tok == ",") continue;
    v.push_back(std::stoi(tok));
  }
  if (v.size() != n * n * 4) return cells;
  for (std::size_t k = 0; k < n * n; ++k) {
    const int* c = &v[k * 4];
    cells.emplace_back(c[0] == 255 && c[1] == 255 ? -1 : c[0] * 256 + c[1], c[2] * 256 + c[3]);
  }
  return cells;
}

TEST_F(EmulatorPty, LinksPointAtPtys) {
  start();
  for (const LinkInfo& l : emulator_->links()) {
    ASSERT_TRUE(fs::is_symlink(l.port)) << l.port;
    EXPECT_EQ(fs::read_symlink(l.port).string(), l.slave);
    EXPECT_EQ(l.slave.rfind("/dev/pts/", 0), 0u);
  }
  EXPECT_TRUE(emulator_->links()[0].initiator);
  EXPECT_FALSE(emulator_->links()[1].initiator);
}

TEST_F(EmulatorPty, TiersStartGivesTheMatrixOfTheWorldsRanges) {
  start();
  SerialClient c(port("anchor1"));
  ASSERT_TRUE(c.ok());
  const std::string boot = c.read_until("Waiting for Start order\r\n", 2.0);
  EXPECT_NE(boot.find("Singled Sided Two Way Ranging INIT"), std::string::npos);
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(c.write("S"));
  const std::string out = c.read_until("Waiting for Start order", 3.0);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(took, 1.5);
  EXPECT_GT(took, 0.8);  // about as long as the firmware's round
  const std::size_t last_handover = out.rfind("viceversa\r\n");
  ASSERT_NE(last_handover, std::string::npos);
  const std::size_t end = out.find("\r\n \r\n Waiting");
  ASSERT_NE(end, std::string::npos) << out;
  const auto cells = parse_matrix(out.substr(last_handover + 11, end - last_handover - 11), 4);
  ASSERT_EQ(cells.size(), 16u) << out;
  const World truth(scenario_.world);
  for (std::size_t i = 0; i < 4; ++i) {
    for (std::size_t j = 0; j < 4; ++j) {
      const auto [mean, sd] = cells[i * 4 + j];
      if (i == j) {
        EXPECT_EQ(mean, 0);
        continue;
      }
      const double d = truth.true_anchor_distance(i, j);
      EXPECT_GE(mean, static_cast<int>(std::floor(d * 100)) - 0) << i << "," << j;
      EXPECT_LE(mean / 100.0, d) << i << "," << j;  // truncated, never rounded up
      EXPECT_LT(d - mean / 100.0, 0.01 + 1e-9);
      EXPECT_EQ(sd, 0);
    }
  }
  // The responder prints its boot line and nothing on 'S'.
  SerialClient r(port("anchor2"));
  EXPECT_EQ(r.read_until("INIT\r\n", 1.0), "Singled Sided Two Way Ranging INIT\r\n");
  r.write("S");
  EXPECT_EQ(r.read_for(0.3), "");
}

TEST_F(EmulatorPty, PansShellEntryAndLecAtTenHertz) {
  start();
  SerialClient c(port("tag1"));
  ASSERT_TRUE(c.ok());
  c.write("lec\r");  // still in TLV mode
  EXPECT_EQ(c.read_until(std::string("\x40\x01\x01", 3), 1.0), std::string("\x40\x01\x01", 3));
  c.write("\r");
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  c.write("\r");
  const std::string banner = c.read_until("dwm> ", 1.0);
  ASSERT_NE(banner.find("dwm> "), std::string::npos) << banner;
  c.write("lec\r");
  EXPECT_NE(c.read_until("dwm> ", 1.0).find("lec\r\n"), std::string::npos);  // echoed
  const auto lines = c.lines_for(1.5);
  std::vector<double> times;
  for (const auto& [t, l] : lines) {
    const std::size_t at = l.find("DIST,");
    ASSERT_NE(at, std::string::npos) << l;
    EXPECT_EQ(l.substr(at).rfind("DIST,4,AN0,0001,", 0), 0u) << l;
    times.push_back(t);
  }
  ASSERT_GE(times.size(), 10u);  // 15 nominal; a loaded machine may delay the first ones
  ASSERT_LE(times.size(), 17u);
  const double period = (times.back() - times.front()) / static_cast<double>(times.size() - 1);
  EXPECT_NEAR(period, 0.1, 0.01);
  c.write("lec\r");
  c.read_until("dwm> ", 1.0);  // lines sent before the toggle come before its prompt
  EXPECT_TRUE(c.lines_for(0.4).empty());
  c.write("quit\r");
  c.read_until("quit\r\n", 1.0);
  c.write("lec\r");
  EXPECT_EQ(c.read_until(std::string("\x40\x01\x01", 3), 1.0), std::string("\x40\x01\x01", 3));
}

// Sends dwm_loc_get and returns the reply: 40 01 00, 41 0D + 13 bytes, then 49 <len> + len bytes.
std::string loc_get(SerialClient& c) {
  c.write(std::string("\x0C\x00", 2));
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  std::string r;
  while (std::chrono::steady_clock::now() < end && !c.hung_up()) {
    if (r.size() >= 20 && r.size() >= 20u + static_cast<uint8_t>(r[19])) break;
    r += c.read_for(0.01);
  }
  return r;
}

TEST_F(EmulatorPty, PansTlvLocGet) {
  start();
  SerialClient c(port("tag2"));
  ASSERT_TRUE(c.ok());
  const std::string r = loc_get(c);
  ASSERT_GE(r.size(), 21u) << r.size();
  EXPECT_EQ(r.substr(0, 3), std::string("\x40\x01\x00", 3));
  EXPECT_EQ(r.substr(3, 2), "\x41\x0D");
  const auto cnt = static_cast<uint8_t>(r[20]);
  ASSERT_EQ(cnt, 4);
  ASSERT_EQ(r.size(), 21u + 20u * cnt);
  const World truth(scenario_.world);
  for (std::size_t k = 0; k < cnt; ++k) {
    uint16_t addr;
    uint32_t mm;
    std::memcpy(&addr, r.data() + 21 + 20 * k, 2);
    std::memcpy(&mm, r.data() + 23 + 20 * k, 4);
    EXPECT_EQ(addr, k + 1);
    EXPECT_NEAR(mm / 1000.0, truth.true_tag_distance(1, k), 0.0015);
  }
}

TEST_F(EmulatorPty, UnplugAndReplug) {
  start();
  const std::string link = port("tag2");
  SerialClient c(link);
  ASSERT_TRUE(c.ok());
  ASSERT_EQ(loc_get(c).size(), 101u);
  emulator_->inject(make_fault(FaultKind::Vanish, link, 0.6));
  EXPECT_TRUE(eventually([&] { return !fs::exists(fs::symlink_status(link)); }, 0.3));
  c.read_for(0.2);
  EXPECT_TRUE(c.hung_up());  // the host sees the device go
  EXPECT_TRUE(emulator_->links()[3].slave.empty());
  EXPECT_TRUE(eventually([&] { return fs::is_symlink(link); }, 1.0));
  EXPECT_EQ(fs::read_symlink(link).string(), emulator_->links()[3].slave);
  SerialClient again(link);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(loc_get(again).size(), 101u);
}

TEST_F(EmulatorPty, GarbageAndTruncatedLines) {
  start();
  SerialClient c(port("tag1"));
  c.write("\r\r");
  ASSERT_NE(c.read_until("dwm> ", 1.0).find("dwm> "), std::string::npos);
  emulator_->inject(make_fault(FaultKind::Garbage, "tag1", 200));  // by file name
  std::string junk;
  for (int k = 0; k < 50 && junk.size() < 200; ++k) junk += c.read_for(0.02);
  EXPECT_GE(junk.size(), 200u);
  c.write("lec\r");
  c.read_until("dwm> ", 1.0);
  c.lines_for(0.25);
  emulator_->inject(make_fault(FaultKind::Truncate, "tag1", 1));
  const auto lines = c.lines_for(0.6);
  ASSERT_GE(lines.size(), 4u);
  std::size_t full = 0;
  for (const auto& [t, l] : lines) full = std::max(full, l.size());
  int shorter = 0;
  for (const auto& [t, l] : lines) shorter += static_cast<double>(l.size()) < 0.8 * static_cast<double>(full) ? 1 : 0;
  EXPECT_EQ(shorter, 1);
}

TEST_F(EmulatorPty, ControlFifoStuckInTlv) {
  EmulatorOptions o;
  o.control_fifo = dir_ / "control";
  start(o);
  ASSERT_EQ(fs::status(o.control_fifo).type(), fs::file_type::fifo);
  {
    std::ofstream fifo(o.control_fifo);
    fifo << "stuck_tlv " << port("tag1") << " 1.0\n";
  }
  const auto sent = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  SerialClient c(port("tag1"));
  c.write("\r\r");
  EXPECT_EQ(c.read_for(0.2), std::string("\x40\x01\x01", 3));
  std::this_thread::sleep_until(sent + std::chrono::milliseconds(1200));
  c.write("\r\r");
  EXPECT_NE(c.read_until("dwm> ", 1.0).find("dwm> "), std::string::npos);
  stop();
  EXPECT_FALSE(fs::exists(o.control_fifo));
}

TEST_F(EmulatorPty, ReplacesAStaleLinkButNeverAFile) {
  fs::create_directories(dir_ / "ports");
  fs::create_symlink("/dev/pts/does-not-exist", dir_ / "ports" / "anchor1");
  std::ofstream(dir_ / "ports" / "tag1") << "precious";
  const Scenario s = load_scenario(dir_ / "deployment.yaml");
  Emulator e(s);
  try {
    e.open();
    ADD_FAILURE() << "clobbered a regular file";
  } catch (const std::runtime_error& ex) {
    EXPECT_NE(std::string(ex.what()).find("refusing to replace"), std::string::npos) << ex.what();
  }
  std::ifstream in(dir_ / "ports" / "tag1");
  std::string content;
  in >> content;
  EXPECT_EQ(content, "precious");
  fs::remove(dir_ / "ports" / "tag1");
  Emulator ok(s);
  ok.open();
  EXPECT_EQ(fs::read_symlink(dir_ / "ports" / "anchor1").string(), ok.links()[0].slave);
}

TEST_F(EmulatorPty, WritesADeploymentPointingAtThePtys) {
  EmulatorOptions o;
  o.write_deployment = dir_ / "out" / "pty.yaml";
  start(o);
  const config::Deployment d = config::load_deployment(o.write_deployment);
  const auto links = emulator_->links();
  ASSERT_EQ(d.devices.size(), links.size());
  for (std::size_t i = 0; i < links.size(); ++i) {
    EXPECT_EQ(d.devices[i].port, links[i].slave);
    EXPECT_EQ(d.devices[i].protocol, links[i].protocol);
    EXPECT_EQ(d.devices[i].id, links[i].id);
  }
}

TEST_F(EmulatorPty, StopsAfterTheConfiguredSteps) {
  std::ofstream(dir_ / "deployment.yaml") << std::string(kConfig) + "  steps: 3\n  ground_truth: truth.csv\n";
  const Scenario s = load_scenario(dir_ / "deployment.yaml");
  ASSERT_EQ(s.steps, 3u);
  Emulator e(s);
  e.open();
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(e.run(), 0);
  EXPECT_NEAR(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.5, 0.2);
  EXPECT_EQ(e.steps_done(), 3u);
  EXPECT_FALSE(fs::exists(fs::symlink_status(dir_ / "ports" / "tag1")));
  std::ifstream truth(dir_ / "truth.csv");
  int rows = 0;
  for (std::string l; std::getline(truth, l);) ++rows;
  EXPECT_EQ(rows, 1 + 4 * 6);  // header + (steps 0..3) x (4 anchors + 2 tags)
}

}  // namespace
}  // namespace uwb::sim
