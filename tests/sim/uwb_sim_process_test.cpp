// uwb_sim as a process: --help, bad configs, links appear and SIGTERM removes them.
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "serial_client.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using uwb::sim::testing::eventually;

struct Child {
  pid_t pid = -1;
  fs::path out, err;
};

class UwbSimProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("uwb_sim_proc_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (child_.pid > 0) {
      ::kill(child_.pid, SIGKILL);
      ::waitpid(child_.pid, nullptr, 0);
    }
    fs::remove_all(dir_);
  }

  void spawn(const std::vector<std::string>& args) {
    child_.out = dir_ / "stdout.txt";
    child_.err = dir_ / "stderr.txt";
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, child_.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, child_.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<std::string> all = {UWB_SIM_BINARY};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    ASSERT_EQ(posix_spawn(&child_.pid, UWB_SIM_BINARY, &fa, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&fa);
  }

  // Waits for the child; returns its exit code, or -1 on a timeout or a signal.
  int wait_exit(double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(timeout_s));
    while (std::chrono::steady_clock::now() < end) {
      int status = 0;
      const pid_t r = ::waitpid(child_.pid, &status, WNOHANG);
      if (r == child_.pid) {
        child_.pid = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return -1;
  }

  static std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  std::string write_config(const std::string& extra_sim = "", const std::string& name = "deployment.yaml") {
    const fs::path f = dir_ / name;
    std::ofstream(f) << "anchors:\n"
                        "  - {id: 1, position: [0, 0, 0]}\n"
                        "  - {id: 2, position: [6, 0, 0]}\n"
                        "  - {id: 3, position: [6, 4, 0]}\n"
                        "devices:\n"
                        "  - {port: ports/a1, protocol: tiers-autocal, role: anchor, id: 1}\n"
                        "  - {port: ports/t1, protocol: pans-tlv, role: tag, id: 5}\n"
                        "sim:\n"
                        "  step_s: 0.1\n"
                        "  ground_truth: truth.csv\n"
                        "  tags: [{id: 5, position: [2, 2, 1]}]\n"
                     << extra_sim;
    return f.string();
  }

  fs::path dir_;
  Child child_;
};

TEST_F(UwbSimProcess, HelpExitsZero) {
  spawn({"--help"});
  EXPECT_EQ(wait_exit(10), 0);
  EXPECT_NE(slurp(child_.out).find("--config"), std::string::npos);
}

TEST_F(UwbSimProcess, BadConfigsExitNonZeroWithOneLine) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{}, "--config is required"},
      {{"--config", (dir_ / "missing.yaml").string()}, "no such file"},
      {{"--config", write_config("  seeed: 4\n", "typo.yaml")}, "sim.seeed: unknown key"},
      {{"--config", write_config("  pans: {max_anchors: many}\n", "bad_value.yaml")}, "sim.pans.max_anchors: expected an integer"},
  };
  for (const auto& [args, expect] : cases) {
    spawn(args);
    EXPECT_EQ(wait_exit(10), 2);
    const std::string err = slurp(child_.err);
    EXPECT_EQ(err.rfind("uwb_sim: ", 0), 0u) << err;
    EXPECT_NE(err.find(expect), std::string::npos) << err;
    ASSERT_FALSE(err.empty());
    EXPECT_EQ(err.find('\n'), err.size() - 1) << "more than one line: " << err;
  }
}

TEST_F(UwbSimProcess, LinksAppearAndSigtermRemovesThem) {
  const std::string cfg = write_config();
  spawn({"--config", cfg, "--log-level", "warn"});
  const fs::path a1 = dir_ / "ports" / "a1", t1 = dir_ / "ports" / "t1";
  ASSERT_TRUE(eventually([&] { return fs::is_symlink(a1) && fs::is_symlink(t1); }, 10.0)) << slurp(child_.err);
  EXPECT_TRUE(eventually([&] { return slurp(child_.out).find("uwb_sim: ready") != std::string::npos; }, 2.0));
  EXPECT_NE(slurp(child_.out).find(a1.string() + " -> /dev/pts/"), std::string::npos) << slurp(child_.out);
  {
    uwb::sim::testing::SerialClient c(a1.string());
    ASSERT_TRUE(c.ok());
    EXPECT_NE(c.read_until("Waiting for Start order", 2.0).find("Waiting for Start order"), std::string::npos);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(::kill(child_.pid, SIGTERM), 0);
  EXPECT_EQ(wait_exit(5), 0) << slurp(child_.err);
  EXPECT_FALSE(fs::exists(fs::symlink_status(a1)));
  EXPECT_FALSE(fs::exists(fs::symlink_status(t1)));
  // Ground truth was written as it ran: a header and 4 rows per step.
  const std::string truth = slurp(dir_ / "truth.csv");
  EXPECT_EQ(truth.rfind("time,step,kind,id,x,y,z\n", 0), 0u);
  EXPECT_GE(std::count(truth.begin(), truth.end(), '\n'), 1 + 4 * 3);
}

TEST_F(UwbSimProcess, StepsOverrideEndsTheRun) {
  spawn({"--config", write_config(), "--steps", "5", "--log-level", "off"});
  EXPECT_EQ(wait_exit(10), 0) << slurp(child_.err);
  EXPECT_FALSE(fs::exists(fs::symlink_status(dir_ / "ports" / "a1")));
}

}  // namespace
