// uwb_launch as a process: it starts the default participants (no sim:, no devices: the
// calibrator and the localizer), restarts a child killed with SIGKILL and counts the restart,
// stops everything on SIGTERM, sends SIGKILL to a child that ignores SIGTERM after the grace, spaces
// the first starts by launch.start_spacing_s, and refuses a bad launch: section with one line and
// exit 2.
#include <signal.h>

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>
#include <string>

#include <gtest/gtest.h>

#include "domains.hpp"
#include "process.hpp"

namespace {
using namespace std::chrono_literals;
using uwb::test::eventually;

constexpr int kDomain = uwb::test::domain::kLaunchSupervisor;

bool alive(pid_t pid) { return ::kill(pid, 0) == 0 || errno != ESRCH; }

std::string deployment(const std::string& extra = "") {
  return "domain_id: " + std::to_string(kDomain) +
         "\nnetwork: launchnet\nanchors:\n  - id: 1\n  - id: 2\n  - id: 3\ncalibrator:\n  period_s: 0\n" + extra;
}

TEST(LaunchSupervisor, RestartsAKilledChildAndStopsAllOnSigterm) {
  uwb::test::TempDir dir("launch_sup");
  uwb::test::Process launch("uwb_launch", {dir.write("d.yaml", deployment()), "--quiet"}, dir.file("launch.log"));
  ASSERT_TRUE(eventually([&] { return uwb::test::last_started_pid(launch.output(), "uwb_calibrator") > 0 &&
                                      uwb::test::last_started_pid(launch.output(), "uwb_localizer") > 0; }, 10s))
      << launch.output();
  const pid_t calibrator = uwb::test::last_started_pid(launch.output(), "uwb_calibrator");
  const pid_t localizer = uwb::test::last_started_pid(launch.output(), "uwb_localizer");
  std::this_thread::sleep_for(1s);  // let it get going: a crash, not a failed start
  ASSERT_EQ(::kill(calibrator, SIGKILL), 0);
  ASSERT_TRUE(eventually([&] { return launch.output().find("restarted uwb_calibrator") != std::string::npos; }, 10s))
      << launch.output();
  EXPECT_NE(launch.output().find("signal 9"), std::string::npos) << launch.output();
  EXPECT_NE(launch.output().find("restart 1)"), std::string::npos) << launch.output();
  const pid_t restarted = uwb::test::last_started_pid(launch.output(), "uwb_calibrator");
  ASSERT_GT(restarted, 0);
  EXPECT_NE(restarted, calibrator);
  EXPECT_TRUE(alive(restarted));
  EXPECT_TRUE(alive(localizer)) << "the others keep running";

  launch.signal(SIGTERM);
  const auto status = launch.wait(15s);
  ASSERT_TRUE(status.has_value()) << "uwb_launch did not stop on SIGTERM\n" << launch.output();
  EXPECT_EQ(*status, 0) << launch.output();
  EXPECT_FALSE(alive(restarted)) << "the calibrator outlived uwb_launch";
  EXPECT_FALSE(alive(localizer)) << "the localizer outlived uwb_launch";
}

TEST(LaunchSupervisor, SigkillsAChildThatIgnoresSigtermAfterTheGrace) {
  uwb::test::TempDir dir("launch_grace");
  const std::string yaml = deployment(
      "launch:\n  grace_s: 1\n  processes:\n"
      "    - {name: stubborn, executable: /bin/sh, pass_config: false, args: [-c, \"trap '' TERM; while :; do sleep 0.1; done\"]}\n");
  uwb::test::Process launch("uwb_launch", {dir.write("d.yaml", yaml), "--quiet"}, dir.file("launch.log"));
  ASSERT_TRUE(eventually([&] { return uwb::test::last_started_pid(launch.output(), "stubborn") > 0; }, 10s)) << launch.output();
  const pid_t child = uwb::test::last_started_pid(launch.output(), "stubborn");
  std::this_thread::sleep_for(300ms);
  launch.signal(SIGINT);
  const auto status = launch.wait(10s);
  ASSERT_TRUE(status.has_value()) << launch.output();
  EXPECT_EQ(*status, 0) << launch.output();
  EXPECT_NE(launch.output().find("ignored SIGTERM"), std::string::npos) << launch.output();
  EXPECT_FALSE(alive(child));
}

TEST(LaunchSupervisor, EndsWhenTheProcessThatEndsTheLaunchExits) {
  uwb::test::TempDir dir("launch_end");
  const std::string yaml = deployment(
      "launch:\n  processes:\n"
      "    - {name: short, executable: /bin/sh, pass_config: false, ends_launch: true, args: [-c, \"sleep 0.5\"]}\n"
      "    - {name: long, executable: /bin/sh, pass_config: false, args: [-c, \"sleep 60\"]}\n");
  const auto [status, out] = uwb::test::run("uwb_launch", {dir.write("d.yaml", yaml), "--quiet"}, 15s);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("the launch is complete"), std::string::npos) << out;
  const pid_t long_pid = uwb::test::last_started_pid(out, "long");
  ASSERT_GT(long_pid, 0) << out;
  EXPECT_FALSE(alive(long_pid));
}

// When `pid` started, in seconds since boot (field 22 of /proc/PID/stat, in clock ticks).
double start_time_s(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream rest(stat.substr(stat.rfind(')') + 2));  // after "pid (comm) "
  std::string field;
  for (int i = 3; i <= 22 && rest >> field; ++i) {
  }
  return std::stod(field) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

TEST(LaunchSupervisor, SpacesTheFirstStartsByStartSpacing) {
  uwb::test::TempDir dir("launch_spacing");
  const std::string yaml = deployment(
      "launch:\n  start_spacing_s: 0.4\n  processes:\n"
      "    - {name: a, executable: /bin/sh, pass_config: false, args: [-c, \"sleep 60\"]}\n"
      "    - {name: b, executable: /bin/sh, pass_config: false, args: [-c, \"sleep 60\"]}\n"
      "    - {name: c, executable: /bin/sh, pass_config: false, args: [-c, \"sleep 60\"]}\n");
  uwb::test::Process launch("uwb_launch", {dir.write("d.yaml", yaml), "--quiet"}, dir.file("launch.log"));
  ASSERT_TRUE(eventually([&] { return uwb::test::last_started_pid(launch.output(), "c") > 0; }, 10s)) << launch.output();
  const double a = start_time_s(uwb::test::last_started_pid(launch.output(), "a"));
  const double b = start_time_s(uwb::test::last_started_pid(launch.output(), "b"));
  const double c = start_time_s(uwb::test::last_started_pid(launch.output(), "c"));
  EXPECT_GE(b - a, 0.35) << launch.output();
  EXPECT_GE(c - b, 0.35) << launch.output();
  launch.signal(SIGTERM);
  ASSERT_TRUE(launch.wait(10s).has_value()) << launch.output();

  const auto [status, out] = uwb::test::run(
      "uwb_launch", {dir.write("e.yaml", deployment("launch:\n  start_spacing_s: 20\n  processes:\n    - {executable: /bin/true}\n"))});
  EXPECT_EQ(status, 2) << out;
  EXPECT_NE(out.find("launch.start_spacing_s: must be in 0..10 seconds"), std::string::npos) << out;
}

TEST(LaunchSupervisor, RefusesABadLaunchSectionWithOneLine) {
  uwb::test::TempDir dir("launch_bad");
  const auto [status, out] = uwb::test::run(
      "uwb_launch", {dir.write("d.yaml", deployment("launch:\n  processes:\n    - {executable: no_such_program_xyz}\n"))});
  EXPECT_EQ(status, 2) << out;
  EXPECT_NE(out.find("launch.processes[0].executable: 'no_such_program_xyz' not found"), std::string::npos) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;

  const auto [status2, out2] = uwb::test::run(
      "uwb_launch", {dir.write("e.yaml", deployment("launch:\n  processes:\n    - {executable: /bin/true, restart: sometimes}\n"))});
  EXPECT_EQ(status2, 2) << out2;
  EXPECT_NE(out2.find("restart: expected never, on-failure or always"), std::string::npos) << out2;
}

}  // namespace
