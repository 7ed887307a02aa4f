#include "uwb/bridge/line_buffer.hpp"

#include <algorithm>
#include <stdexcept>

namespace uwb::bridge {

LineBuffer::LineBuffer(std::size_t max_line) : max_(max_line) {
  if (max_ == 0) throw std::invalid_argument("LineBuffer: max_line must be at least 1");
  buf_.reserve(std::min<std::size_t>(max_ + 1, 4096));
}

LineBuffer::Result LineBuffer::push(char c) {
  if (discarding_) {
    if (c != '\n') {
      ++discarded_;
      return Result::Pending;
    }
    dropped_ = discarded_;  // the '\n' itself is not counted
    discarding_ = false;
    discarded_ = 0;
    return Result::DroppedLine;
  }
  if (c == '\n') {
    line_.assign(buf_);
    if (!line_.empty() && line_.back() == '\r') line_.pop_back();
    buf_.clear();
    return Result::Line;
  }
  // One byte beyond the cap is tolerated so that a '\r' of a line of exactly max_ bytes fits.
  if (buf_.size() > max_ || (buf_.size() == max_ && c != '\r')) {
    discarding_ = true;
    discarded_ = buf_.size() + 1;
    buf_.clear();
    return Result::Pending;
  }
  buf_.push_back(c);
  return Result::Pending;
}

std::string_view LineBuffer::pending() const { return buf_; }

void LineBuffer::erase_pending_suffix(std::size_t n) {
  buf_.resize(buf_.size() - std::min(n, buf_.size()));
}

std::size_t LineBuffer::clear() {
  const std::size_t n = discarding_ ? discarded_ : buf_.size();
  buf_.clear();
  discarding_ = false;
  discarded_ = 0;
  return n;
}

}  // namespace uwb::bridge
