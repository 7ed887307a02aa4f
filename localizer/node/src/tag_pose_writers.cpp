#include "uwb/localizer_node/tag_pose_writers.hpp"

#include <spdlog/spdlog.h>

#include "uwb/dds/topics.hpp"

namespace uwb::localizer_node {

TagPoseWriters::TagPoseWriters(dds::Participant& participant)
    : participant_(participant), thread_([this] { run(); }) {}

TagPoseWriters::~TagPoseWriters() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void TagPoseWriters::publish(uint16_t tag, const Pose& pose) {
  PoseWriter* writer = nullptr;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = writers_.find(tag);
    if (it == writers_.end()) {
      // A writer made now has no reader matched yet: this pose would be left out by it anyway.
      if (wanted_.insert(tag).second) wake_.notify_one();
      return;
    }
    writer = it->second.get();
  }
  writer->publish_if_read(pose);
}

void TagPoseWriters::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stopping_ || !wanted_.empty(); });
    if (stopping_) return;
    const uint16_t tag = *wanted_.begin();
    lock.unlock();
    std::unique_ptr<PoseWriter> made;
    try {
      made = std::make_unique<PoseWriter>(participant_, dds::tag_pose_topic(tag), dds::kTagPoseProfile);
    } catch (const std::exception& e) {
      spdlog::error("tag {:04x}: no pose writer: {}", tag, e.what());
    }
    lock.lock();
    wanted_.erase(tag);
    if (made) writers_.emplace(tag, std::move(made));
  }
}

}  // namespace uwb::localizer_node
