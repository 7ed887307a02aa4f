#include "uwb/bridge/pans_tlv_parser.hpp"

#include <gtest/gtest.h>

#include <random>

#include "contract_bytes.hpp"

namespace uwb::bridge {
namespace {

using Bytes = std::vector<uint8_t>;

Bytes operator+(Bytes a, const Bytes& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::vector<TlvReply> feed_all(PansTlvParser& p, const Bytes& b) { return p.feed(b.data(), b.size()); }

const test::TlvPos kOwn{1500, -2500, 300, 77};
const std::vector<test::TlvTagEntry> kTagEntries = {
    {0x022E, 3440, 100, {7940, 8030, 0, 100}},
    {0x9280, 5680, 90, {7950, 0, 0, 100}},
    {0xDCAE, 7760, 80, {0, 8030, -10, 100}},
    {0x5431, 8730, 70, {0, 0, 0, 100}},
};

bool same(const TlvReply& a, const TlvReply& b) {
  auto pos_eq = [](const TlvPosition& p, const TlvPosition& q) {
    return p.x_mm == q.x_mm && p.y_mm == q.y_mm && p.z_mm == q.z_mm && p.quality == q.quality;
  };
  if (a.error != b.error || a.position.has_value() != b.position.has_value()) return false;
  if (a.position && !pos_eq(*a.position, *b.position)) return false;
  if (a.tag_ranges.has_value() != b.tag_ranges.has_value() || a.anchor_ranges.has_value() != b.anchor_ranges.has_value()) return false;
  if (a.tag_ranges) {
    if (a.tag_ranges->size() != b.tag_ranges->size()) return false;
    for (std::size_t k = 0; k < a.tag_ranges->size(); ++k) {
      const auto& x = (*a.tag_ranges)[k];
      const auto& y = (*b.tag_ranges)[k];
      if (x.anchor_addr != y.anchor_addr || x.distance_mm != y.distance_mm || x.distance_quality != y.distance_quality ||
          !pos_eq(x.anchor_position, y.anchor_position)) {
        return false;
      }
    }
  }
  if (a.anchor_ranges) {
    if (a.anchor_ranges->size() != b.anchor_ranges->size()) return false;
    for (std::size_t k = 0; k < a.anchor_ranges->size(); ++k) {
      const auto& x = (*a.anchor_ranges)[k];
      const auto& y = (*b.anchor_ranges)[k];
      if (x.addr != y.addr || x.distance_mm != y.distance_mm || x.quality != y.quality) return false;
    }
  }
  return true;
}

TEST(PansTlv, RequestIsLocGet) {
  const auto r = encode_loc_get();
  EXPECT_EQ(r[0], 0x0C);
  EXPECT_EQ(r[1], 0x00);
}

TEST(PansTlvParser, ParsesATagReply) {
  PansTlvParser p;
  const auto replies = feed_all(p, test::tlv_tag_reply(kOwn, kTagEntries));
  ASSERT_EQ(replies.size(), 1u);  // complete at the end of the 49 TLV, no idle needed
  const auto& r = replies[0];
  EXPECT_EQ(r.error, 0);
  ASSERT_TRUE(r.position);
  EXPECT_EQ(r.position->x_mm, 1500);
  EXPECT_EQ(r.position->y_mm, -2500);
  EXPECT_EQ(r.position->z_mm, 300);
  EXPECT_EQ(r.position->quality, 77);
  ASSERT_TRUE(r.tag_ranges);
  EXPECT_FALSE(r.anchor_ranges);
  ASSERT_EQ(r.tag_ranges->size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ((*r.tag_ranges)[k].anchor_addr, kTagEntries[k].addr);
    EXPECT_EQ((*r.tag_ranges)[k].distance_mm, kTagEntries[k].dist_mm);
    EXPECT_EQ((*r.tag_ranges)[k].distance_quality, kTagEntries[k].qf);
    EXPECT_EQ((*r.tag_ranges)[k].anchor_position.x_mm, kTagEntries[k].pos.x);
    EXPECT_EQ((*r.tag_ranges)[k].anchor_position.z_mm, kTagEntries[k].pos.z);
  }
  EXPECT_FALSE(p.mid_frame());
  EXPECT_EQ(p.stats().frames_ok, 1u);
  EXPECT_EQ(p.stats().bytes_dropped, 0u);
}

TEST(PansTlvParser, ParsesTheContractBytesWrittenByHand) {
  const Bytes b = {0x40, 0x01, 0x00,                                   // ok
                   0x41, 0x0D, 0xE8, 0x03, 0, 0, 0xFF, 0xFF, 0xFF, 0xFF, 0x00, 0x00, 0x00, 0x00, 0x32,  // 1000, -1, 0, 50
                   0x49, 0x15, 0x01,                                   // one anchor
                   0x34, 0x12, 0x10, 0x27, 0, 0, 0x5A, 1, 0, 0, 0, 2, 0, 0, 0, 3, 0, 0, 0, 0x64};
  PansTlvParser p;
  const auto replies = feed_all(p, b);
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(replies[0].position->x_mm, 1000);
  EXPECT_EQ(replies[0].position->y_mm, -1);
  EXPECT_EQ(replies[0].position->quality, 50);
  ASSERT_EQ(replies[0].tag_ranges->size(), 1u);
  const auto& e = (*replies[0].tag_ranges)[0];
  EXPECT_EQ(e.anchor_addr, 0x1234);
  EXPECT_EQ(e.distance_mm, 10000u);
  EXPECT_EQ(e.distance_quality, 90);
  EXPECT_EQ(e.anchor_position.x_mm, 1);
  EXPECT_EQ(e.anchor_position.y_mm, 2);
  EXPECT_EQ(e.anchor_position.z_mm, 3);
  EXPECT_EQ(e.anchor_position.quality, 100);
}

TEST(PansTlvParser, ParsesAnAnchorReply) {
  PansTlvParser p;
  const std::vector<test::TlvAnchorEntry> entries = {
      {0xDECA0000000A1234ull, 10000, 100}, {0xDECA000000005678ull, 14142, 95}, {0x0000000000000003ull, 0, 0}};
  const auto replies = feed_all(p, test::tlv_anchor_reply(kOwn, entries));
  ASSERT_EQ(replies.size(), 1u);
  ASSERT_TRUE(replies[0].anchor_ranges);
  EXPECT_FALSE(replies[0].tag_ranges);
  ASSERT_EQ(replies[0].anchor_ranges->size(), 3u);
  EXPECT_EQ((*replies[0].anchor_ranges)[0].addr, 0xDECA0000000A1234ull);
  EXPECT_EQ((*replies[0].anchor_ranges)[1].distance_mm, 14142u);
  EXPECT_EQ((*replies[0].anchor_ranges)[1].quality, 95);
}

TEST(PansTlvParser, EmptyRangeListsAreReplies) {
  PansTlvParser p;
  EXPECT_EQ(feed_all(p, test::tlv_tag_reply(kOwn, {})).size(), 1u);
  EXPECT_EQ(feed_all(p, test::tlv_anchor_reply(kOwn, {})).size(), 1u);
}

TEST(PansTlvParser, ErrorRepliesStandAlone) {
  PansTlvParser p;
  const auto replies = feed_all(p, Bytes{0x40, 0x01, 0x01, 0x40, 0x01, 0x04});
  ASSERT_EQ(replies.size(), 2u);
  EXPECT_EQ(replies[0].error, 1);
  EXPECT_EQ(replies[1].error, 4);
  EXPECT_FALSE(replies[0].position);
  EXPECT_STREQ(tlv_error_text(1), "unknown command or broken TLV");
  EXPECT_STREQ(tlv_error_text(200), "unknown error");
}

TEST(PansTlvParser, ReplyWithoutRangesEndsOnIdleOrOnTheNextReply) {
  const Bytes pos_only = {0x40, 0x01, 0x00, 0x41, 0x0D, 1, 0, 0, 0, 2, 0, 0, 0, 3, 0, 0, 0, 9};
  PansTlvParser p;
  EXPECT_TRUE(feed_all(p, pos_only).empty());
  EXPECT_TRUE(p.mid_frame());
  const auto at_idle = p.idle();
  ASSERT_EQ(at_idle.size(), 1u);
  EXPECT_EQ(at_idle[0].position->z_mm, 3);
  EXPECT_FALSE(at_idle[0].tag_ranges);

  const auto next = feed_all(p, pos_only + test::tlv_tag_reply(kOwn, kTagEntries));
  ASSERT_EQ(next.size(), 2u);
  EXPECT_FALSE(next[0].tag_ranges);
  EXPECT_TRUE(next[1].tag_ranges);
}

TEST(PansTlvParser, GarbageBeforeAReplyIsDroppedAndCounted) {
  PansTlvParser p;
  const Bytes junk = {0x00, 0xFF, 0x40, 0x02, 0x40, 0x01, 0x09, 0x13};  // incl. a false "40" and "40 01 09"
  const auto replies = feed_all(p, junk + test::tlv_tag_reply(kOwn, kTagEntries));
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_TRUE(replies[0].tag_ranges);
  EXPECT_EQ(p.stats().bytes_dropped, junk.size());
}

TEST(PansTlvParser, LengthThatDoesNotMatchTheCountIsDropped) {
  auto bad = test::tlv_tag_reply(kOwn, kTagEntries);
  bad[20] = 3;  // cnt 3, but len says 4 entries
  PansTlvParser p;
  EXPECT_TRUE(feed_all(p, bad).empty());
  EXPECT_EQ(p.stats().frames_dropped, 1u);
  const auto replies = feed_all(p, test::tlv_tag_reply(kOwn, kTagEntries));
  ASSERT_EQ(replies.size(), 1u);

  auto bad_pos = test::tlv_tag_reply(kOwn, kTagEntries);
  bad_pos[4] = 0x0C;  // 41 with length 12
  PansTlvParser q;
  EXPECT_TRUE(feed_all(q, bad_pos).empty());
  EXPECT_EQ(q.stats().frames_dropped, 1u);
  const auto after = feed_all(q, test::tlv_tag_reply(kOwn, kTagEntries));
  ASSERT_EQ(after.size(), 1u);
  EXPECT_TRUE(same(after[0], replies[0]));
}

TEST(PansTlvParser, TruncatedReplyIsDroppedAtIdle) {
  const auto full = test::tlv_tag_reply(kOwn, kTagEntries);
  PansTlvParser p;
  const Bytes cut(full.begin(), full.begin() + 40);
  EXPECT_TRUE(feed_all(p, cut).empty());
  EXPECT_TRUE(p.idle().empty());
  EXPECT_EQ(p.stats().frames_dropped, 1u);
  EXPECT_EQ(p.stats().bytes_dropped, cut.size());
  EXPECT_EQ(feed_all(p, full).size(), 1u);
}

TEST(PansTlvParser, UnknownTlvsAreSkipped) {
  auto reply = test::tlv_tag_reply(kOwn, kTagEntries);
  const Bytes extra = {0x5A, 0x03, 0x40, 0x41, 0x49};  // a TLV whose value looks like types
  reply.insert(reply.begin() + 3, extra.begin(), extra.end());
  PansTlvParser p;
  const auto replies = feed_all(p, reply);
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(replies[0].tag_ranges->size(), 4u);
}

TEST(PansTlvParser, OverLongReplyIsDropped) {
  Bytes b = {0x40, 0x01, 0x00};
  for (int k = 0; k < 10; ++k) {  // 10 × 257 bytes of unknown TLVs
    b.push_back(0x77);
    b.push_back(0xFF);
    b.insert(b.end(), 255, 0x11);
  }
  PansTlvParser p;
  EXPECT_TRUE(feed_all(p, b).empty());
  EXPECT_GE(p.stats().frames_dropped, 1u);
  EXPECT_LE(p.buffered_bytes(), 260u);
  p.idle();
  EXPECT_EQ(feed_all(p, test::tlv_tag_reply(kOwn, kTagEntries)).size(), 1u);
}

TEST(PansTlvParser, AnyChunkingGivesTheSameReplies) {
  Bytes stream;
  for (int k = 0; k < 10; ++k) {
    stream = stream + test::tlv_tag_reply(kOwn, kTagEntries);
    if (k % 3 == 0) stream = stream + Bytes{0x40, 0x01, 0x02};
    if (k % 4 == 0) stream = stream + Bytes{0x13, 0x37};
    stream = stream + test::tlv_anchor_reply(kOwn, {{k + 1ull, 1000u * k, 50}});
  }
  PansTlvParser whole;
  const auto a = feed_all(whole, stream);
  ASSERT_EQ(a.size(), 24u);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 30; ++trial) {
    PansTlvParser chunked;
    std::vector<TlvReply> c;
    for (std::size_t pos = 0; pos < stream.size();) {
      const std::size_t len = trial == 0 ? 1 : std::min<std::size_t>(stream.size() - pos, 1 + rng() % 50);
      auto r = chunked.feed(stream.data() + pos, len);
      c.insert(c.end(), r.begin(), r.end());
      pos += len;
    }
    ASSERT_EQ(c.size(), a.size());
    for (std::size_t k = 0; k < a.size(); ++k) EXPECT_TRUE(same(a[k], c[k]));
    EXPECT_EQ(chunked.stats().bytes_dropped, whole.stats().bytes_dropped);
  }
  EXPECT_EQ(whole.stats().bytes_dropped, 6u);
}

}  // namespace
}  // namespace uwb::bridge
