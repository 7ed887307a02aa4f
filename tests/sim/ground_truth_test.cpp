// Ground truth CSV: written rows read back equal to the world.
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "uwb/sim/ground_truth.hpp"
#include "world_fixture.hpp"

namespace uwb::sim {
namespace {

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("uwb_sim_test_" + std::to_string(::getpid()) + "_" + name);
}

TEST(GroundTruth, RoundTrip) {
  const auto file = temp_file("gt/truth.csv");
  World w(testing::paper_world(4));
  std::vector<std::vector<Eigen::Vector3d>> anchors;
  {
    GroundTruthWriter out(file);
    for (int s = 0; s <= 10; ++s) {
      if (s > 0) w.step();
      out.write(w, 1000.0 + w.time());
      anchors.push_back(w.anchor_positions());
    }
  }
  const auto rows = read_ground_truth(file);
  ASSERT_EQ(rows.size(), 11u * 7u);
  EXPECT_EQ(rows[0].kind, EntityKind::Anchor);
  EXPECT_EQ(rows[0].id, 1);
  EXPECT_DOUBLE_EQ(rows[0].time, 1000.0);
  const GroundTruthRow& last_tag = rows.back();
  EXPECT_EQ(last_tag.kind, EntityKind::Tag);
  EXPECT_EQ(last_tag.id, 0x1003);
  EXPECT_EQ(last_tag.step, 10u);
  EXPECT_NEAR(last_tag.time, 1005.0, 1e-6);
  EXPECT_NEAR((last_tag.position - w.tag_position(2)).norm(), 0.0, 1e-4);
  for (std::size_t s = 0; s <= 10; ++s) {
    for (std::size_t i = 0; i < 4; ++i) {
      const GroundTruthRow& r = rows[s * 7 + i];
      EXPECT_EQ(r.step, s);
      EXPECT_NEAR((r.position - anchors[s][i]).norm(), 0.0, 1e-4);
    }
  }
  std::filesystem::remove_all(file.parent_path());
}

TEST(GroundTruth, BadFileNamesTheLine) {
  const auto file = temp_file("bad.csv");
  {
    std::ofstream f(file);
    f << "time,step,kind,id,x,y,z\n0,0,anchor,1,0,0,0\n0,0,robot,1,0,0,0\n";
  }
  try {
    read_ground_truth(file);
    ADD_FAILURE() << "accepted a bad kind";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(":3:"), std::string::npos) << e.what();
  }
  std::filesystem::remove(file);
  EXPECT_THROW(GroundTruthWriter("/proc/definitely/not/writable.csv"), std::runtime_error);
}

}  // namespace
}  // namespace uwb::sim
