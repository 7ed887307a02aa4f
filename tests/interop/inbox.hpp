// Bounded waiting for the interop test: a predicate polled until a deadline, and an inbox that a
// Fast DDS reader's handler fills while the test thread waits for the first message.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>

namespace uwb::interop {

template <typename Predicate>
bool wait_until(std::chrono::milliseconds timeout, Predicate done) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

template <typename Message>
class Inbox {
 public:
  void push(const Message& m) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      messages_.push_back(m);
    }
    arrived_.notify_all();
  }
  // The oldest message not yet popped, waiting at most `timeout`.
  std::optional<Message> pop(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!arrived_.wait_for(lock, timeout, [this] { return !messages_.empty(); })) return std::nullopt;
    Message m = messages_.front();
    messages_.pop_front();
    return m;
  }

 private:
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::deque<Message> messages_;
};

}  // namespace uwb::interop
