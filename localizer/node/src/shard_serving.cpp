#include "uwb/localizer_node/shard_serving.hpp"

#include <spdlog/spdlog.h>

#include "uwb/dds/topics.hpp"
#include "uwb/dds/wall_clock.hpp"

namespace uwb::localizer_node {

ShardServing::ShardServing(dds::Participant& participant, const std::string& network, int shard, int shards,
                           ShardView::Clock::duration grace, ShardHandover& handover, OnChange on_change)
    : shard_(shard), shards_(shards), view_(shard, shards, ShardView::Clock::now(), grace), handover_(handover),
      on_change_(std::move(on_change)),
      presence_(participant, dds::kLocalizerShards, network, shard, shards, kLease, [this] {
        // Not under mutex_: a write of ours may deliver in-process on our own thread. A wake-up
        // lost between the thread's check and its wait costs at most kTick.
        heard_ = true;
        wake_.notify_one();
      }) {
  const auto now = ShardView::Clock::now();
  handover_.update(view_.alive(now), {}, dds::wall_now_s());
  alive_ = handover_.filter_view(dds::wall_now_s());
  awaited_ = handover_.awaited();
  spdlog::info("shard {} of {}: fixes none of its tags until the shards alive hand them over", shard_, shards_);
  on_change_(alive_);
  thread_ = std::thread([this] { run(); });
}

ShardServing::~ShardServing() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void ShardServing::run() {
  auto next_announcement = ShardView::Clock::now();
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait_for(lock, kTick, [this] { return stopping_ || heard_; });
    if (stopping_) break;
    heard_ = false;  // before the look: a word arriving during it wakes the next
    const auto now = ShardView::Clock::now();
    const double wall = dds::wall_now_s();
    std::map<int, ShardHandover::Word> words;
    dds::ShardMask others = 0;
    for (const auto& [member, values] : presence_.others_heard(now)) {
      others |= dds::ShardMask{1} << member;
      words[member] = ShardHandover::decode(values).value_or(ShardHandover::Word{});
    }
    // Alive: the shards heard, and those the shards heard hear (not yet heard here).
    view_.set_others_alive(others | (ShardHandover::reported(words) & ~(dds::ShardMask{1} << shard_)));
    const ShardHandover::Word before = handover_.word();
    const std::map<int, double> received_before = handover_.received();
    const bool handed = handover_.update(view_.alive(now), words, wall);
    if (ready_ && (handed || now >= next_announcement)) {
      presence_.announce(ShardHandover::encode(handover_.word()));
      next_announcement = now + kAnnouncePeriod;
    }
    log_handovers(before, received_before);
    const dds::ShardMask filter = handover_.filter_view(wall);
    if (filter == alive_) continue;
    alive_ = filter;
    lock.unlock();
    on_change_(filter);
    lock.lock();
  }
}

// Who handed what to whom, in the log: each hand-over this shard makes or receives, once.
void ShardServing::log_handovers(const ShardHandover::Word& before, const std::map<int, double>& received_before) {
  const ShardHandover::Word now = handover_.word();
  for (const auto& [k, h] : now.handed_over) {
    const auto it = before.handed_over.find(k);
    if (it != before.handed_over.end() && it->second.incarnation == h.incarnation) continue;
    if (h.stamp_s > 0.0)
      spdlog::info("shard {} of {}: shard {} is back (incarnation {:016x}): its tags are its own from the updates "
                   "stamped after {:.3f}",
                   shard_, shards_, k, h.incarnation, h.stamp_s);
    else
      spdlog::info("shard {} of {}: shard {} is there (incarnation {:016x}): its tags are its own", shard_, shards_, k,
                   h.incarnation);
  }
  for (const auto& [k, stamp] : handover_.received()) {
    const auto it = received_before.find(k);
    if (it != received_before.end() && it->second == stamp) continue;
    if (stamp > 0.0)
      spdlog::info("shard {} of {}: shard {} handed its tags over from the updates stamped after {:.3f}", shard_,
                   shards_, k, stamp);
    else
      spdlog::info("shard {} of {}: shard {} leaves its tags to it", shard_, shards_, k);
  }
  const dds::ShardMask awaited = handover_.awaited();
  if (awaited != awaited_ && awaited != 0)
    spdlog::info("shard {} of {}: waiting for shards {} to hand its tags over", shard_, shards_,
                 dds::shard_list(awaited));
  awaited_ = awaited;
}

}  // namespace uwb::localizer_node
