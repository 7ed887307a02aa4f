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
      pending_.emplace_back(tag, pose);
      wake_.notify_one();
      return;
    }
    writer = it->second.get();
  }
  writer->publish_if_read(pose);
}

void TagPoseWriters::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stopping_ || !pending_.empty(); });
    if (stopping_) return;
    std::vector<std::pair<uint16_t, Pose>> poses;
    poses.swap(pending_);
    lock.unlock();
    for (const auto& [tag, pose] : poses) {
      PoseWriter* writer = nullptr;
      {
        std::lock_guard<std::mutex> find(mutex_);
        const auto it = writers_.find(tag);
        if (it != writers_.end()) writer = it->second.get();
      }
      if (writer == nullptr) {
        try {
          auto made = std::make_unique<PoseWriter>(participant_, dds::tag_pose_topic(tag), dds::kTagPoseProfile);
          writer = made.get();
          std::lock_guard<std::mutex> keep(mutex_);
          writers_.emplace(tag, std::move(made));
        } catch (const std::exception& e) {
          spdlog::error("tag {:04x}: no pose writer: {}", tag, e.what());
          continue;
        }
      }
      writer->publish_if_read(pose);
    }
    lock.lock();
  }
}

}  // namespace uwb::localizer_node
