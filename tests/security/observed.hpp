// Samples a test reader has seen, shared between the reader's worker thread and the test.
#pragma once

#include <mutex>
#include <vector>

namespace uwb::test::security {

template <typename T>
class Observed {
 public:
  void add(const T& t) {
    std::lock_guard<std::mutex> l(mutex_);
    items_.push_back(t);
  }
  std::vector<T> snapshot() const {
    std::lock_guard<std::mutex> l(mutex_);
    return items_;
  }
  size_t size() const {
    std::lock_guard<std::mutex> l(mutex_);
    return items_.size();
  }
  template <typename Pred>
  bool any(Pred pred) const {
    std::lock_guard<std::mutex> l(mutex_);
    for (const auto& t : items_)
      if (pred(t)) return true;
    return false;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<T> items_;
};

}  // namespace uwb::test::security
