// ShardHandover: which tag updates a localizer shard fixes while shards go and come back, with the
// shards' words exchanged by hand (no DDS, hand-made wall clocks).
#include <gtest/gtest.h>

#include <array>
#include <map>
#include <memory>

#include "uwb/localizer_node/shard_handover.hpp"

namespace {
using uwb::localizer_node::ShardHandover;
using uwb::dds::ShardMask;
using uwb::dds::shard_of;

constexpr ShardMask kAll = 0b111;

// A tag that shard `owner` serves among all three and `fallback` would serve without it.
uint16_t tag_of(int owner, int fallback) {
  for (uint16_t t = 1; t < 1000; ++t)
    if (shard_of(t, kAll) == owner && shard_of(t, kAll & ~(ShardMask{1} << owner)) == fallback) return t;
  ADD_FAILURE() << "no tag of shard " << owner << " falling back to " << fallback;
  return 0;
}

// Three shards whose words reach each other when `hear` says so.
struct Shards {
  std::array<std::unique_ptr<ShardHandover>, 3> s;
  uint64_t next_incarnation = 100;
  Shards() {
    for (int k = 0; k < 3; ++k) start(k, 9.0);
  }
  void start(int k, double start_s) { s[k] = std::make_unique<ShardHandover>(k, 3, ++next_incarnation, start_s); }
  // Shard k hears the shards in `from` (and takes `alive` as alive).
  bool hear(int k, ShardMask from, ShardMask alive, double wall) {
    std::map<int, ShardHandover::Word> words;
    for (int m = 0; m < 3; ++m)
      if (m != k && (from >> m & 1u)) words[m] = s[m]->word();
    return s[k]->update(alive, words, wall);
  }
  // Everyone up hears everyone else up, twice (hand-overs answered).
  void settle(ShardMask up, double wall) {
    for (int round = 0; round < 2; ++round)
      for (int k = 0; k < 3; ++k)
        if (up >> k & 1u) hear(k, up, up, wall);
  }
  ShardHandover& operator[](int k) { return *s[k]; }
};

TEST(ShardHandover, EveryUpdateHasOneShardOnceTheyHaveHeardEachOther) {
  Shards x;
  const uint16_t tag = tag_of(1, 0);
  EXPECT_FALSE(x[1].serves(tag, 10.0, 10.0));  // nobody has handed it over yet
  x.settle(kAll, 10.0);
  for (double stamp : {10.5, 11.0}) {
    EXPECT_TRUE(x[1].serves(tag, stamp, 11.0));
    EXPECT_FALSE(x[0].serves(tag, stamp, 11.0));
    EXPECT_FALSE(x[2].serves(tag, stamp, 11.0));
  }
  // Nobody had taken shard 1's tags: they were its own from the start, but not from before it.
  EXPECT_EQ(x[0].word().handed_over.at(1).stamp_s, 0.0);
  EXPECT_TRUE(x[1].serves(tag, 9.5, 11.0));
  EXPECT_FALSE(x[0].serves(tag, 9.5, 11.0));
  EXPECT_FALSE(x[1].serves(tag, 8.9, 11.0));
}

TEST(ShardHandover, ARestartedShardServesNothingUntilTheOthersHaveHeardItThenOnlyNewerUpdates) {
  Shards x;
  x.settle(kAll, 10.0);
  const uint16_t via0 = tag_of(1, 0), via2 = tag_of(1, 2);
  // Shard 1 killed: the others no longer hear it and take its tags, each its part.
  x.settle(0b101, 20.0);
  EXPECT_TRUE(x[0].serves(via0, 20.1, 20.1));
  EXPECT_TRUE(x[2].serves(via2, 20.1, 20.1));
  EXPECT_FALSE(x[0].serves(via2, 20.1, 20.1));
  // Restarted at 26 s: it hears the others (their last words: nothing handed to it), they do not
  // hear it yet. It counts every shard alive (its grace) and serves none of its tags.
  x.start(1, 26.0);
  x.hear(1, 0b101, kAll, 26.0);
  EXPECT_EQ(x[1].awaited(), 0b101u);
  for (double stamp : {25.9, 26.0, 27.4}) {
    EXPECT_FALSE(x[1].serves(via0, stamp, 27.4));
    EXPECT_FALSE(x[1].serves(via2, stamp, 27.4));
    EXPECT_TRUE(x[0].serves(via0, stamp, 27.4));  // still shard 0's, as before
  }
  // Shard 0 hears it at 27.5 s and hands over at once (its word changed: say it now): it still
  // fixes what is stamped up to the hand-over stamp (kLead later), no more.
  EXPECT_TRUE(x.hear(0, 0b110, kAll, 27.5));
  const double handed = 27.5 + ShardHandover::kLead;
  EXPECT_EQ(x[0].word().handed_over.at(1).stamp_s, handed);
  EXPECT_TRUE(x[0].serves(via0, handed, 27.5));
  EXPECT_FALSE(x[0].serves(via0, handed + 0.001, 27.5));
  // Shard 1 hears it: from then on the updates after the stamp are its own; whatever a writer's
  // history replays to it (stamped before) is not.
  x.hear(1, 0b101, kAll, 27.51);
  EXPECT_EQ(x[1].awaited(), 0b100u);
  EXPECT_TRUE(x[1].serves(via0, handed + 0.001, 27.51));
  EXPECT_FALSE(x[1].serves(via0, handed, 27.51));
  EXPECT_FALSE(x[1].serves(via0, 26.5, 27.51));
  EXPECT_FALSE(x[1].serves(via2, 27.6, 27.6));  // shard 2 has not heard it yet
  EXPECT_TRUE(x[2].serves(via2, 27.6, 27.6));
  x.hear(2, 0b011, kAll, 27.7);
  x.hear(1, 0b101, kAll, 27.7);
  EXPECT_EQ(x[1].awaited(), 0u);
  EXPECT_TRUE(x[1].serves(via2, 27.8, 27.8));
  EXPECT_FALSE(x[2].serves(via2, 27.8, 27.8));
  EXPECT_FALSE(x[0].serves(via2, 27.8, 27.8));
}

// Its first word, before it has heard anyone (or been heard), counts every shard alive: the
// others keep their own tags, those that fall back to it included.
TEST(ShardHandover, AStartingShardLeavesTheOthersTheirOwnTags) {
  Shards x;
  x.settle(kAll, 10.0);
  x.settle(0b101, 20.0);
  x.start(1, 27.0);
  const uint16_t own = tag_of(0, 1);
  EXPECT_TRUE(x[0].serves(own, 27.4, 27.4));
  x.hear(0, 0b110, kAll, 27.5);
  EXPECT_TRUE(x[0].serves(own, 27.6, 27.6));
  // Once it is past its grace without having heard shard 0, it takes shard 0's tags: shard 0
  // leaves them to it until it hears shard 0 and hands them back.
  x.hear(1, 0b100, 0b110, 29.0);
  x.hear(0, 0b110, kAll, 29.0);
  EXPECT_FALSE(x[0].serves(own, 29.1, 29.1));
  x.hear(1, 0b101, kAll, 29.2);
  x.hear(0, 0b110, kAll, 29.2);
  const double back = x[1].word().handed_over.at(0).stamp_s;
  EXPECT_FALSE(x[0].serves(own, back, 29.3));
  EXPECT_TRUE(x[1].serves(own, back, 29.3));  // it had taken it: ours up to its hand-over stamp
  EXPECT_TRUE(x[0].serves(own, back + 0.001, 29.3));
  EXPECT_FALSE(x[1].serves(own, back + 0.001, 29.3));
}

// Shard 1, restarted, hears shard 2 but not yet shard 0 (discovery is not symmetric): shard 2's
// word says it hears 0, so shard 1 keeps counting 0 alive past its grace (ShardServing adds the
// reported shards to the view) and takes none of 0's tags; once 0 is gone for everyone it does.
TEST(ShardHandover, AShardHeardByTheOthersIsNotTakenForGone) {
  Shards x;
  x.settle(kAll, 10.0);
  std::map<int, ShardHandover::Word> heard{{2, x[2].word()}};
  EXPECT_EQ(x[2].word().heard, kAll);
  EXPECT_EQ(ShardHandover::reported(heard) & ~ShardMask{0b010}, 0b101u);
  const uint16_t of0 = tag_of(0, 1);
  x.start(1, 20.0);
  x.hear(1, 0b100, 0b010 | 0b100 | (ShardHandover::reported(heard) & ~ShardMask{0b010}), 22.0);
  EXPECT_EQ(x[1].alive(), kAll);
  EXPECT_FALSE(x[1].serves(of0, 22.1, 22.1));
  EXPECT_TRUE(x[0].serves(of0, 22.1, 22.1));
  // Shard 0 killed: 2 no longer hears it, and says so; 1 drops it and takes its part.
  x.settle(0b110, 23.0);
  heard = {{2, x[2].word()}};
  EXPECT_EQ(ShardHandover::reported(heard), 0b110u);
  x.hear(1, 0b100, 0b110, 23.1);
  EXPECT_TRUE(x[1].serves(of0, 23.2, 23.2));
}

// Shard 0 hears the restarted shard 1, which does not hear shard 0 yet: shard 1 could not learn
// of a hand-over, so shard 0 keeps its tags (its word says -1) until shard 1's word says it hears 0.
TEST(ShardHandover, TheTagsAreHandedBackOnlyOnceTheShardComingBackHearsUs) {
  Shards x;
  x.settle(kAll, 10.0);
  x.settle(0b101, 20.0);
  const uint16_t via0 = tag_of(1, 0);
  x.start(1, 25.0);
  x.hear(1, 0b100, kAll, 25.1);  // it hears shard 2 only
  EXPECT_FALSE(x.hear(0, 0b110, kAll, 25.2) && x[0].word().handed_over.at(1).stamp_s >= 0.0);
  EXPECT_EQ(x[0].word().handed_over.at(1).stamp_s, -1.0);
  EXPECT_EQ(x[0].filter_view(26.0), 0b101u);  // its reader still gets them
  EXPECT_TRUE(x[0].serves(via0, 26.0, 26.0));
  x.hear(1, 0b100, kAll, 26.0);
  EXPECT_FALSE(x[1].serves(via0, 26.0, 26.0));
  // It hears shard 0 at 26.5 s: shard 0 hands over at its next word.
  x.hear(1, 0b101, kAll, 26.5);
  EXPECT_FALSE(x[1].serves(via0, 26.6, 26.6));
  EXPECT_TRUE(x.hear(0, 0b110, kAll, 26.6));
  const double handed = 26.6 + ShardHandover::kLead;
  EXPECT_EQ(x[0].word().handed_over.at(1).stamp_s, handed);
  x.hear(1, 0b101, kAll, 26.61);
  EXPECT_FALSE(x[0].serves(via0, handed + 0.01, 26.7));
  EXPECT_TRUE(x[1].serves(via0, handed + 0.01, 26.7));
  EXPECT_TRUE(x[0].serves(via0, handed, 26.7));
  EXPECT_FALSE(x[1].serves(via0, handed, 26.7));
}

TEST(ShardHandover, TheHandOverStampIsNotBeforeTheNewestUpdateServed) {
  Shards x;
  x.settle(kAll, 10.0);
  x.settle(0b101, 20.0);
  const uint16_t via0 = tag_of(1, 0);
  EXPECT_TRUE(x[0].serves(via0, 30.2, 30.0));  // the bridges' clock runs 0.2 s ahead
  x.start(1, 29.9);
  x.hear(1, 0b101, kAll, 29.95);
  x.hear(0, 0b110, kAll, 30.0);
  EXPECT_EQ(x[0].word().handed_over.at(1).stamp_s, 30.2 + ShardHandover::kLead);
}

TEST(ShardHandover, AShardBackBeforeTheOthersNoticedItWasGoneGetsNothingTwice) {
  Shards x;
  x.settle(kAll, 10.0);
  const uint16_t via0 = tag_of(1, 0);
  // Killed and started again within the lease: shard 0 never took its tags, and does not now.
  x.start(1, 20.0);
  x.hear(1, 0b101, kAll, 20.0);
  EXPECT_FALSE(x[1].serves(via0, 20.05, 20.05));  // shard 0 has not heard this incarnation
  x.hear(0, 0b110, kAll, 20.1);
  EXPECT_FALSE(x[0].serves(via0, 20.1, 20.1));
  x.hear(1, 0b101, kAll, 20.1);
  EXPECT_FALSE(x[1].serves(via0, 19.95, 20.1));  // before its start: its last incarnation's
  EXPECT_TRUE(x[1].serves(via0, 20.05, 20.1));   // nobody's since the kill: its own
}

TEST(ShardHandover, AGoneShardNeedsNoHandOver) {
  Shards x;
  x.settle(0b011, 10.0);  // shard 2 never came (after the grace: not alive)
  const uint16_t via2 = tag_of(1, 2), via0 = tag_of(1, 0);
  EXPECT_TRUE(x[1].serves(via0, 11.0, 11.0));
  // A tag of shard 1 that falls back to 2: without 2, it falls back to 0, which handed over.
  EXPECT_TRUE(x[1].serves(via2, 11.0, 11.0));
  // Alone: every tag.
  ShardHandover alone(1, 3, 7, 9.0);
  alone.update(0b010, {}, 10.0);
  EXPECT_TRUE(alone.serves(via0, 10.0, 10.0));
  EXPECT_TRUE(alone.serves(tag_of(0, 1), 10.0, 10.0));
}

TEST(ShardHandover, TheFilterKeepsAShardsTagsComingUntilPastItsHandOver) {
  Shards x;
  x.settle(kAll, 10.0);
  x.settle(0b101, 20.0);
  EXPECT_EQ(x[0].filter_view(20.0), 0b101u);
  x.start(1, 29.9);
  x.hear(1, 0b101, kAll, 29.95);
  x.hear(0, 0b110, kAll, 30.0);
  EXPECT_EQ(x[0].alive(), kAll);
  const double until = 30.0 + ShardHandover::kLead + ShardHandover::kFilterDelay;
  EXPECT_EQ(x[0].filter_view(until - 0.01), 0b101u);
  EXPECT_EQ(x[0].filter_view(until), kAll);
  // Gone again: forgotten, and handed over anew when heard again.
  x.hear(0, 0b100, 0b101, 31.0);
  EXPECT_EQ(x[0].word().handed_over.count(1), 0u);
}

TEST(ShardHandover, AClockSetBackDoesNotStopAShard) {
  Shards x;
  x.settle(kAll, 1000.0);
  x.settle(0b101, 1001.0);
  x.start(1, 1002.0);
  x.settle(kAll, 1002.0);
  const uint16_t tag = tag_of(1, 0);
  EXPECT_FALSE(x[1].serves(tag, 500.0, 1003.0));  // before the hand-over: another's
  EXPECT_TRUE(x[1].serves(tag, 500.0, 500.0));    // the clock was set back by 500 s
}

TEST(ShardHandover, WordsGoOnTheWireAndBack) {
  ShardHandover::Word w;
  w.incarnation = 0xfeedbeef01234567ull;
  w.alive = 0b101;
  w.heard = 0b100;
  w.handed_over[2] = {0x42, 1767225600.123456};
  w.handed_over[0] = {0xffffffffffffffffull, 5.5};
  const ShardHandover::Values v = ShardHandover::encode(w);
  ASSERT_EQ(v.size(), 5u);
  EXPECT_EQ(v[0], (std::pair<std::string, std::string>{"incarnation", "feedbeef01234567"}));
  EXPECT_EQ(v[1], (std::pair<std::string, std::string>{"alive", "0000000000000005"}));
  EXPECT_EQ(v[2], (std::pair<std::string, std::string>{"heard", "0000000000000004"}));
  EXPECT_EQ(v[4], (std::pair<std::string, std::string>{"handed_over.2", "0000000000000042 1767225600.123456"}));
  const auto back = ShardHandover::decode(v);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->incarnation, w.incarnation);
  EXPECT_EQ(back->alive, 0b101u);
  EXPECT_EQ(back->heard, 0b100u);
  ASSERT_EQ(back->handed_over.size(), 2u);
  EXPECT_EQ(back->handed_over.at(2).incarnation, 0x42u);
  EXPECT_NEAR(back->handed_over.at(2).stamp_s, 1767225600.123456, 1e-6);
  EXPECT_EQ(back->handed_over.at(0).incarnation, 0xffffffffffffffffull);
  // No incarnation (an older shard), or a malformed one: no word. Malformed hand-overs are skipped.
  EXPECT_FALSE(ShardHandover::decode({}));
  EXPECT_FALSE(ShardHandover::decode({{"incarnation", "xyz"}}));
  const auto partial = ShardHandover::decode({{"incarnation", "1"}, {"handed_over.x", "1 2"}, {"handed_over.1", "1"}});
  ASSERT_TRUE(partial);
  EXPECT_TRUE(partial->handed_over.empty());
}

}  // namespace
