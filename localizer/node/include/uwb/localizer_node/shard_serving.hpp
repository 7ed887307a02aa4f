// A localizer shard's share of the tags, kept current: a thread that says the shard is there
// (once it is ready), watches which other shards are and what they say (uwb/dds/presence.hpp),
// keeps the hand-over of tags between them (ShardHandover: the node asks it, per update, whether
// the update is this shard's), and hands every change of the shards its /uwb/ranges filter takes
// to `on_change` (the node re-filters its reader there, and logs who serves what). A shard gone is
// noticed kLease after its last word; one that comes back, as soon as its first word arrives.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include "uwb/dds/presence.hpp"
#include "uwb/localizer_node/shard_handover.hpp"
#include "uwb/localizer_node/shard_view.hpp"

namespace uwb::localizer_node {

class ShardServing {
 public:
  // Every update of a gone shard's tags until the others notice is lost: with a third of 600 tags
  // at 10 Hz that is 2000 updates a second, so noticing within ~0.17 s keeps a kill to < 0.1 % of
  // a minute's updates. Five announcements fit in a lease: a busy shard is not taken for gone.
  static constexpr std::chrono::milliseconds kTick{10};
  static constexpr std::chrono::milliseconds kAnnouncePeriod{30};
  static constexpr std::chrono::milliseconds kLease{150};

  using OnChange = std::function<void(dds::ShardMask alive)>;
  // `on_change` is called once from the constructor with the first view, then on the thread.
  // `handover` outlives this object.
  ShardServing(dds::Participant& participant, const std::string& network, int shard, int shards,
               ShardView::Clock::duration grace, ShardHandover& handover, OnChange on_change);
  ~ShardServing();
  ShardServing(const ShardServing&) = delete;
  ShardServing& operator=(const ShardServing&) = delete;

  // The shard can fix its tags (it has a map): it says so at once (before its first fix), then
  // every kAnnouncePeriod and at once at every hand-over; the others hand its tags over to it.
  void ready() {
    if (!ready_.exchange(true)) presence_.announce(ShardHandover::encode(handover_.word()));
  }

 private:
  void run();
  void log_handovers(const ShardHandover::Word& before, const std::map<int, double>& received_before);

  const int shard_;
  const int shards_;
  ShardView view_;
  ShardHandover& handover_;
  OnChange on_change_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::atomic<bool> heard_{false};  // another shard's word arrived since the last look
  dds::Presence presence_;
  dds::ShardMask alive_ = 0;  // the last view handed to on_change_ (the constructor, then the thread)
  dds::ShardMask awaited_ = 0;  // the shards whose hand-over this one waits for, as last logged
  std::atomic<bool> ready_{false};
  std::thread thread_;
};

}  // namespace uwb::localizer_node
