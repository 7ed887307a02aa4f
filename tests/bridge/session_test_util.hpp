// Helpers for driving sessions with scripted bytes and times.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "uwb/bridge/session.hpp"

namespace uwb::bridge::test {

inline const TimePoint kT0 = TimePoint{} + std::chrono::hours(1);
inline TimePoint at_ms(long ms) { return kT0 + std::chrono::milliseconds(ms); }

inline void feed(Session& s, const std::string& bytes, TimePoint now) {
  s.on_bytes(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), now);
}
inline void feed(Session& s, const std::vector<uint8_t>& bytes, TimePoint now) {
  s.on_bytes(bytes.data(), bytes.size(), now);
}

template <class T>
std::vector<T> events_of(Session& s) {
  std::vector<T> out;
  for (auto& e : s.take_events())
    if (auto* p = std::get_if<T>(&e)) out.push_back(std::move(*p));
  return out;
}

}  // namespace uwb::bridge::test
