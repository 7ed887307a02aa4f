#include "uwb/localizer_node/shard_serving.hpp"

#include "uwb/dds/topics.hpp"

namespace uwb::localizer_node {

ShardServing::ShardServing(dds::Participant& participant, const std::string& network, int shard, int shards,
                           ShardView::Clock::duration grace, OnChange on_change)
    : view_(shard, shards, ShardView::Clock::now(), grace), on_change_(std::move(on_change)),
      presence_(participant, dds::kLocalizerShards, network, shard, shards, kLease) {
  alive_ = view_.alive(ShardView::Clock::now());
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
  while (!wake_.wait_for(lock, kTick, [this] { return stopping_; })) {
    const auto now = ShardView::Clock::now();
    if (ready_ && now >= next_announcement) {
      presence_.announce();
      next_announcement = now + kAnnouncePeriod;
    }
    view_.set_others_alive(presence_.others_alive(now));
    const dds::ShardMask alive = view_.alive(now);
    if (alive == alive_) continue;
    alive_ = alive;
    lock.unlock();
    on_change_(alive);
    lock.lock();
  }
}

}  // namespace uwb::localizer_node
