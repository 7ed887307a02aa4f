// Localizer shards: which shard serves a tag (rendezvous hashing), and the content filter that
// the writers of /uwb/ranges evaluate on the serialized RangeArray.
#include <array>
#include <map>
#include <vector>

#include <gtest/gtest.h>

#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>

#include "uwb/dds/cdr.hpp"
#include "uwb/dds/tag_shard_filter.hpp"
#include "uwb/dds/tag_shards.hpp"

namespace {
using namespace uwb::dds;
namespace msg = uwb_msgs::msg;

std::array<int, 3> share_counts(const std::vector<uint16_t>& tags, ShardMask alive) {
  std::array<int, 3> n{};
  for (uint16_t t : tags) ++n[static_cast<std::size_t>(shard_of(t, alive))];
  return n;
}

std::vector<uint16_t> consecutive_tags(int n) {
  std::vector<uint16_t> tags;
  for (int i = 1; i <= n; ++i) tags.push_back(static_cast<uint16_t>(i));
  return tags;
}

TEST(TagShards, SharesAreEvenForConsecutiveAndScatteredIds) {
  std::vector<uint16_t> scattered;
  for (uint32_t i = 0; i < 3000; ++i) scattered.push_back(static_cast<uint16_t>(i * 40503u + 0x1234u));
  for (const auto& tags : {consecutive_tags(3000), scattered}) {
    const auto n = share_counts(tags, all_shards(3));
    for (int c : n) EXPECT_NEAR(c, 1000, 100) << n[0] << " " << n[1] << " " << n[2];
  }
}

TEST(TagShards, AShardGoneMovesOnlyItsTagsAndTheyComeBack) {
  const auto tags = consecutive_tags(3000);
  const ShardMask all = all_shards(3), without_1 = all & ~ShardMask{2};
  std::map<int, int> moved_to;
  for (uint16_t t : tags) {
    const int before = shard_of(t, all), during = shard_of(t, without_1);
    if (before != 1) EXPECT_EQ(during, before) << "tag " << t << " moved although its shard stayed";
    else ++moved_to[during];
    EXPECT_EQ(shard_of(t, all), before);  // the same answer every time: no state
  }
  // Shard 1's tags spread over the two left, about half each.
  EXPECT_EQ(moved_to.count(1), 0u);
  EXPECT_NEAR(moved_to[0], moved_to[2], 150);
}

TEST(TagShards, NoShardAliveServesNothingAndMasksRoundTrip) {
  EXPECT_EQ(shard_of(7, 0), -1);
  EXPECT_EQ(shard_of(7, ShardMask{1} << 5), 5);
  EXPECT_EQ(all_shards(1), 1u);
  EXPECT_EQ(all_shards(64), ~ShardMask{0});
  EXPECT_EQ(shard_list(0b1011), "0,1,3");
  EXPECT_EQ(shard_list(0), "none");
  for (ShardMask m : {ShardMask{0}, ShardMask{5}, ~ShardMask{0}, ShardMask{0x8000000000000001ull}})
    EXPECT_EQ(parse_mask_parameter(mask_parameter(m)), m);
  for (const char* bad : {"", "5", "000000000000000g", "00000000000000000", "000000000000000A"})
    EXPECT_FALSE(parse_mask_parameter(bad)) << bad;
}

msg::Range range(uint16_t initiator, uint8_t kind) {
  msg::Range r;
  r.initiator(initiator);
  r.responder(1);
  r.kind(kind);
  r.distance(3.5f);
  r.stddev(0.05f);
  r.samples(1);
  return r;
}

std::vector<uint8_t> cdr_of(const std::vector<msg::Range>& ranges, const std::string& frame = "net0") {
  msg::RangeArray a;
  a.header().frame_id(frame);
  a.header().stamp().sec(12);
  a.round(3);
  a.ranges(ranges);
  return to_cdr<msg::RangeArrayPubSubType>(a);
}

// A tag of each shard among 3.
std::array<uint16_t, 3> tag_per_shard() {
  std::array<uint16_t, 3> t{};
  std::array<bool, 3> found{};
  for (uint16_t id = 1; !(found[0] && found[1] && found[2]); ++id) {
    const int s = shard_of(id, all_shards(3));
    if (!found[static_cast<std::size_t>(s)]) t[static_cast<std::size_t>(s)] = id;
    found[static_cast<std::size_t>(s)] = true;
  }
  return t;
}

TEST(TagShardFilter, PassesASampleToTheShardsOfItsTagsOnly) {
  const auto t = tag_per_shard();
  const ShardMask all = all_shards(3);
  const auto one = cdr_of({range(t[1], 1), range(t[1], 1)});
  EXPECT_FALSE(serves_any_tag(one.data(), one.size(), 0, all));
  EXPECT_TRUE(serves_any_tag(one.data(), one.size(), 1, all));
  EXPECT_FALSE(serves_any_tag(one.data(), one.size(), 2, all));
  // Shard 1 gone: its tag goes to one of the others, and only one.
  const ShardMask without_1 = all & ~ShardMask{2};
  EXPECT_NE(serves_any_tag(one.data(), one.size(), 0, without_1), serves_any_tag(one.data(), one.size(), 2, without_1));
  // Two tags in one sample: both their shards get it (each fixes its own tag).
  const auto two = cdr_of({range(t[0], 1), range(t[2], 1)}, "a much longer network name than net0");
  EXPECT_TRUE(serves_any_tag(two.data(), two.size(), 0, all));
  EXPECT_FALSE(serves_any_tag(two.data(), two.size(), 1, all));
  EXPECT_TRUE(serves_any_tag(two.data(), two.size(), 2, all));
}

TEST(TagShardFilter, RefusesRoundsEmptySamplesAndBrokenBytes) {
  const auto t = tag_per_shard();
  const ShardMask all = all_shards(3);
  // An anchor-anchor round whose initiator happens to be a shard-0 tag id: no shard wants it.
  const auto round = cdr_of({range(t[0], 0), range(t[0], 0)});
  const auto empty = cdr_of({});
  for (int s = 0; s < 3; ++s) {
    EXPECT_FALSE(serves_any_tag(round.data(), round.size(), s, all));
    EXPECT_FALSE(serves_any_tag(empty.data(), empty.size(), s, all));
  }
  // Every prefix of a good sample that cuts its tag range off is refused, without reading past it.
  const auto good = cdr_of({range(t[0], 1)});
  ASSERT_TRUE(serves_any_tag(good.data(), good.size(), 0, all));
  for (std::size_t n = 0; n + 2 < good.size(); ++n) {
    std::vector<uint8_t> cut(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(n));
    EXPECT_FALSE(serves_any_tag(cut.empty() ? nullptr : cut.data(), cut.size(), 0, all)) << n << " bytes";
  }
  // A length that claims more ranges than the bytes hold.
  auto lying = good;
  lying[4 + 4 + 4 + 4 + 8 + 4] = 0xff;  // the low byte of the ranges' count (encapsulation, stamp, "net0\0" + pad, round)
  EXPECT_NO_FATAL_FAILURE(serves_any_tag(lying.data(), lying.size(), 0, all));
}

}  // namespace
