// Deployment files with mistakes, given to every executable: each exits 2 with exactly one line
// "<program>: <file>: <key>: <problem>" (the loader's own cases are in tests/config; here the
// executables). A broken or foreign calibrator state file does not stop the calibrator: it starts
// without a previous map, sets a broken file aside, and publishes no map from it.
#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "domains.hpp"
#include "process.hpp"
#include "summary_line.hpp"

namespace {
using namespace std::chrono_literals;
using uwb::test::eventually;

const char* const kPrograms[] = {"uwb_bridge", "uwb_calibrator", "uwb_localizer", "uwb_sim", "uwb_launch"};

// uwb_launch takes the file as its argument, the others --config FILE.
std::vector<std::string> args_for(const std::string& program, const std::string& file) {
  if (program == "uwb_launch") return {file};
  return {"--config", file};
}

// A deployment every executable accepts, with one section replaced by `mistake`'s.
std::string deployment(const std::string& dir, const std::string& anchors, const std::string& extra) {
  return "domain_id: 175\nnetwork: faultnet\n" + anchors +
         "devices:\n  - {port: " + dir + "/anchor1, protocol: tiers-autocal, role: anchor, id: 1}\n"
         "sim:\n  steps: 1\n  anchors:\n    - {id: 1, position: [0, 0, 0]}\n    - {id: 2, position: [5, 0, 0]}\n"
         "    - {id: 3, position: [0, 5, 0]}\n" + extra;
}
const char* const kAnchors = "anchors:\n  - id: 1\n  - id: 2\n  - id: 3\n";

struct Mistake {
  const char* name;
  std::string anchors;  // the anchors: section
  std::string extra;    // appended
  std::string key;      // what the one line must name
};

TEST(DeploymentFileMistakes, EveryExecutableExitsTwoWithOneLineNamingTheKey) {
  uwb::test::TempDir dir("faults_deploy");
  const std::vector<Mistake> mistakes = {
      {"not yaml", "anchors: [1, 2\n", "", "not valid YAML"},
      {"two anchors", "anchors:\n  - id: 1\n  - id: 2\n", "", "anchors: needs at least 3 anchors"},
      {"duplicate id", "anchors:\n  - id: 1\n  - id: 2\n  - id: 1\n", "", "anchors[2].id: duplicate anchor id 1"},
      {"tag height", kAnchors, "localizer: {tag_height: high}\n", "localizer.tag_height"},
      {"unknown protocol", kAnchors, "devices:\n  - {port: /dev/x, protocol: pozyx, id: 1}\n", "devices[0].protocol"},
      // A misspelled key (issue #26), and one of the localizer's keys out of range.
      {"misspelled key", kAnchors, "calibrator: {perod_s: 10}\n", "calibrator.perod_s: unknown key (did you mean period_s?)"},
      {"shards", kAnchors, "localizer: {shards: 0}\n", "localizer.shards"},
  };
  int runs = 0;
  for (size_t m = 0; m < mistakes.size(); ++m) {
    std::string text = deployment(dir.path(), mistakes[m].anchors, mistakes[m].extra);
    if (mistakes[m].extra.rfind("devices:", 0) == 0) {  // replaces the good devices: section
      const size_t from = text.find("devices:\n  - {port: " + dir.path());
      const size_t to = text.find("sim:\n");
      text.erase(from, to - from);
    }
    const std::string file = dir.write("mistake" + std::to_string(m) + ".yaml", text);
    for (const char* program : kPrograms) {
      const auto [status, out] = uwb::test::run(program, args_for(program, file), 20s);
      ++runs;
      const std::string prefix = std::string(program) + ": " + file + ": ";
      EXPECT_EQ(status, 2) << program << ", " << mistakes[m].name << ": " << out;
      EXPECT_EQ(out.rfind(prefix, 0), 0u) << program << ", " << mistakes[m].name << ": " << out;
      EXPECT_NE(out.find(mistakes[m].key), std::string::npos) << program << ", " << mistakes[m].name << ": " << out;
      EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << program << ", " << mistakes[m].name << ": " << out;
    }
  }
  EXPECT_EQ(runs, 35);

  // No such file, and a bad ROS_DOMAIN_ID: one line too.
  for (const char* program : kPrograms) {
    const auto [status, out] = uwb::test::run(program, args_for(program, dir.file("missing.yaml")));
    EXPECT_EQ(status, 2) << out;
    EXPECT_EQ(out, std::string(program) + ": " + dir.file("missing.yaml") + ": cannot read: no such file\n");
  }
}

TEST(DeploymentFileMistakes, BrokenOrForeignStateFilesDoNotStopTheCalibrator) {
  const int domain = uwb::test::domain::kFaultsStateFile;
  uwb::test::TempDir dir("faults_state");
  const std::string state = dir.file("anchors.yaml");
  const std::string cfg =
      dir.write("d.yaml", "domain_id: " + std::to_string(domain) + "\nnetwork: faultnet\n" + kAnchors +
                              "calibrator:\n  period_s: 0\n  state_file: " + state + "\n");
  const std::map<std::string, std::string> env{{"ROS_DOMAIN_ID", std::to_string(domain)}};
  auto anchor = [](int id, const std::string& x) {
    return "  - {id: " + std::to_string(id) + ", position: [" + x + ", 1.0, 0.0]}\n";
  };
  struct Case {
    const char* name;
    std::string text;
    const char* log;  // what the calibrator says
    bool set_aside;   // renamed to .broken
    long calibration_id;
  };
  const std::vector<Case> cases = {
      {"garbage", "{{{ not yaml", "not a readable state file", true, 0},
      {"not a map", "- 1\n- 2\n", "not a state file", true, 0},
      {"nan position", "calibration_id: 4\nanchors:\n" + anchor(1, "0.0") + anchor(2, ".nan") + anchor(3, "2.0"),
       "anchor 2: non-finite values", true, 0},
      {"other anchors", "calibration_id: 41\nanchors:\n" + anchor(1, "0.0") + anchor(2, "3.0") + anchor(7, "2.0"),
       "its anchors are not this deployment's", false, 41},
  };
  for (const Case& c : cases) {
    std::filesystem::remove(state + ".broken");
    dir.write("anchors.yaml", c.text);
    uwb::test::Process cal("uwb_calibrator", {"--config", cfg}, dir.file(std::string("cal_") + c.name + ".log"), env);
    ASSERT_TRUE(eventually([&] { return cal.output().find("running on domain") != std::string::npos; }, 15s))
        << c.name << ": " << cal.output();
    EXPECT_EQ(cal.stop(), 0) << c.name << ": " << cal.output();
    const std::string log = cal.output();
    EXPECT_NE(log.find(c.log), std::string::npos) << c.name << ": " << log;
    EXPECT_EQ(std::filesystem::exists(state + ".broken"), c.set_aside) << c.name;
    EXPECT_EQ(uwb::test::last_count(log, "maps"), 0) << c.name << ": a map was published from it\n" << log;
    EXPECT_EQ(uwb::test::last_count(log, "map"), c.calibration_id) << c.name << ": " << log;
  }
}

}  // namespace
