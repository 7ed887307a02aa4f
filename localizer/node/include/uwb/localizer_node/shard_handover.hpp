// Which tag updates one localizer shard fixes (localizer.shards > 1), DDS-free and thread-safe:
// the shards alive (ShardView's), plus the hand-over of a tag between two shards by its updates'
// stamps, so that an update is fixed once even while a shard comes back.
//
// Each start of a shard is an incarnation (a random number). A shard that hears another's
// incarnation for the first time hands over to it as soon as that one hears it too (its word's
// `heard`; until then it could not learn of the hand-over, so its tags stay here, `handed_over.K`
// says -1): when it had taken that one's tags (it was gone), it takes a hand-over stamp (its wall clock, or the newest stamp it has fixed if that
// is later, plus kLead), else 0, and says it on /uwb/localizer/shards (`handed_over.K`:
// incarnation and stamp). A shard never fixes an update stamped before its own start (a writer's
// history replayed to its new reader: its last incarnation's, or another's). From then on:
//   - the shard that hands over fixes the other's tags only up to that stamp (and only when it had
//     taken them over: the other was gone before), so updates in flight are still fixed;
//   - the shard that comes back fixes a tag of its own only when the shard that would serve that
//     tag without it has handed it over, and then only updates stamped after that hand-over. So it
//     serves nothing until the others have heard it, and never what a writer's history (keep last
//     100) replays to its late-joining reader: those were fixed by the others.
// A shard that counts another as alive without having heard it (its start-up grace) serves none
// of that one's tags and never did: its word (`alive`) hands them over from the start.
// A shard that is gone (not heard within the lease) needs no hand-over: its tags are taken at once.
// The stamps are the updates' own (the bridges'), compared with the shards' wall clocks: across
// hosts the clocks are expected to agree within a few ms (NTP); a skew of d puts d of the tags'
// updates on one side or the other at a hand-back.
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "uwb/dds/tag_shards.hpp"
#include "uwb/dds/wall_clock.hpp"

namespace uwb::localizer_node {

class ShardHandover {
 public:
  // The shard that hands over keeps fixing the other's updates stamped up to kLead after it heard
  // it, and keeps receiving them (its /uwb/ranges filter unchanged) until kFilterDelay past that:
  // the hand-over reaches the shard coming back before its updates do, and no update falls between.
  static constexpr double kLead = 0.05;         // s
  static constexpr double kFilterDelay = 0.25;  // s

  struct HandOver {
    uint64_t incarnation = 0;  // of the shard handed to
    double stamp_s = 0.0;      // updates stamped after it are that shard's
  };
  // What a shard says besides its number (the values of its announcement).
  struct Word {
    uint64_t incarnation = 0;
    dds::ShardMask alive = 0;             // the shards it counts as alive (it serves none of their tags)
    dds::ShardMask heard = 0;             // itself and the shards it heard within the lease
    std::map<int, HandOver> handed_over;  // shard -> to which incarnation of it, from when
  };
  using Values = std::vector<std::pair<std::string, std::string>>;
  static Values encode(const Word& word);
  // nullopt when the values name no incarnation (an older shard's announcement: then it hands
  // nothing over, and its tags are taken as before, at once).
  static std::optional<Word> decode(const Values& values);
  // The shards that the shards heard say they hear (their `heard`): a shard that cannot hear
  // another yet (discovery is not symmetric: seconds apart on a loaded host) counts it alive while
  // the others hear it, instead of taking its tags. A shard gone is dropped by all once each has
  // noticed it (within the lease and one word).
  static dds::ShardMask reported(const std::map<int, Word>& heard);

  // `shard` of `shards`, a new incarnation (random) started now, or the one given, started at
  // `start_s` (wall clock). No validation: ShardView refuses a bad shard.
  ShardHandover(int shard, int shards);
  ShardHandover(int shard, int shards, uint64_t incarnation, double start_s);
  ShardHandover(const ShardHandover&) = delete;
  ShardHandover& operator=(const ShardHandover&) = delete;

  // Per tag update (the receive thread): whether this shard fixes `tag`'s update stamped
  // `stamp_s` (0: unstamped) when the wall clock reads `wall_now_s`.
  bool serves(uint16_t tag, double stamp_s, double wall_now_s);
  bool serves(uint16_t tag, double stamp_s) { return serves(tag, stamp_s, dds::wall_now_s()); }

  // The shards alive (ShardView::alive: itself, those heard, and during its grace the unheard),
  // and the word of every shard heard within the lease. Returns whether this shard's own word
  // changed (a hand-over: say it at once). The first call only sets the view.
  bool update(dds::ShardMask alive, const std::map<int, Word>& heard, double wall_now_s);

  Word word() const;
  dds::ShardMask alive() const;
  // The shards alive as this shard's /uwb/ranges filter takes them: a shard handed its tags back
  // is left out until kFilterDelay after the hand-over stamp (the filter keeps sending them here).
  dds::ShardMask filter_view(double wall_now_s) const;
  // The shards alive that have not handed this shard its tags yet (their tags stay theirs).
  dds::ShardMask awaited() const;
  // Shard -> the stamp from which it handed this incarnation its tags.
  std::map<int, double> received() const;

 private:
  struct Given : HandOver {
    bool took_over = false;  // the shard was gone here before: its tags were ours until the stamp
    bool pending = false;    // ... and still are: it does not hear us yet (no stamp yet)
  };
  bool handed_to_me(int by, double stamp_s, double wall_now_s) const;
  bool after_start(double stamp_s, double wall_now_s) const;

  const int shard_;
  const int shards_;
  const uint64_t incarnation_;
  const double start_s_;
  mutable std::mutex mutex_;
  bool started_ = false;
  dds::ShardMask alive_;
  dds::ShardMask heard_ = 0;           // itself and the shards heard at the last update
  double newest_served_s_ = 0.0;       // the newest stamp fixed here
  std::map<int, Given> given_;         // shard -> what this shard handed over to it
  std::map<int, double> received_;     // shard -> the stamp it handed this incarnation its tags from
};

}  // namespace uwb::localizer_node
