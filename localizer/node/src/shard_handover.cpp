#include "uwb/localizer_node/shard_handover.hpp"

#include <chrono>
#include <cstdlib>
#include <random>

#include <fmt/format.h>

#include "uwb/dds/wall_clock.hpp"

namespace uwb::localizer_node {

namespace {

constexpr dds::ShardMask bit(int shard) { return dds::ShardMask{1} << shard; }

std::optional<uint64_t> parse_hex(const std::string& text) {
  if (text.empty() || text.size() > 16) return std::nullopt;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 16);
  if (*end != '\0') return std::nullopt;
  return static_cast<uint64_t>(v);
}

uint64_t random_incarnation() {
  std::random_device device;
  std::seed_seq seed{device(), device(),
                     static_cast<unsigned>(std::chrono::steady_clock::now().time_since_epoch().count())};
  std::mt19937_64 gen(seed);
  uint64_t v = 0;
  while (v == 0) v = gen();  // 0 is an announcement without one
  return v;
}

constexpr const char* kHandedOver = "handed_over.";

}  // namespace

ShardHandover::Values ShardHandover::encode(const Word& word) {
  Values v;
  v.emplace_back("incarnation", fmt::format("{:016x}", word.incarnation));
  v.emplace_back("alive", dds::mask_parameter(word.alive));
  v.emplace_back("heard", dds::mask_parameter(word.heard));
  for (const auto& [shard, h] : word.handed_over)
    v.emplace_back(kHandedOver + std::to_string(shard), fmt::format("{:016x} {:.6f}", h.incarnation, h.stamp_s));
  return v;
}

std::optional<ShardHandover::Word> ShardHandover::decode(const Values& values) {
  Word w;
  for (const auto& [key, value] : values) {
    if (key == "incarnation") {
      const auto inc = parse_hex(value);
      if (!inc || *inc == 0) return std::nullopt;
      w.incarnation = *inc;
    } else if (key == "alive") {
      w.alive = dds::parse_mask_parameter(value).value_or(0);
    } else if (key == "heard") {
      w.heard = dds::parse_mask_parameter(value).value_or(0);
    } else if (key.rfind(kHandedOver, 0) == 0) {
      char* end = nullptr;
      const std::string number = key.substr(std::char_traits<char>::length(kHandedOver));
      const long shard = std::strtol(number.c_str(), &end, 10);
      if (number.empty() || *end != '\0' || shard < 0 || shard >= dds::kMaxShards) continue;
      const auto space = value.find(' ');
      if (space == std::string::npos) continue;
      const auto inc = parse_hex(value.substr(0, space));
      const std::string stamp = value.substr(space + 1);
      const double stamp_s = std::strtod(stamp.c_str(), &end);
      if (!inc || stamp.empty() || *end != '\0') continue;
      w.handed_over[static_cast<int>(shard)] = {*inc, stamp_s};
    }
  }
  if (w.incarnation == 0) return std::nullopt;
  return w;
}

dds::ShardMask ShardHandover::reported(const std::map<int, Word>& heard) {
  dds::ShardMask m = 0;
  for (const auto& [k, w] : heard) m |= w.heard;
  return m;
}

ShardHandover::ShardHandover(int shard, int shards)
    : ShardHandover(shard, shards, random_incarnation(), dds::wall_now_s()) {}

ShardHandover::ShardHandover(int shard, int shards, uint64_t incarnation, double start_s)
    : shard_(shard), shards_(shards), incarnation_(incarnation), start_s_(start_s), alive_(dds::all_shards(shards)) {}

bool ShardHandover::after_start(double stamp_s, double wall_now_s) const {
  return !(stamp_s > 0.0) || stamp_s > start_s_ || dds::clock_set_back(start_s_, wall_now_s);
}

bool ShardHandover::handed_to_me(int by, double stamp_s, double wall_now_s) const {
  const auto it = received_.find(by);
  if (it == received_.end()) return false;  // it still serves the tag
  return !(stamp_s > 0.0) || stamp_s > it->second || dds::clock_set_back(it->second, wall_now_s);
}

bool ShardHandover::serves(uint16_t tag, double stamp_s, double wall_now_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  const int owner = dds::shard_of(tag, alive_);
  bool ok = false;
  if (owner == shard_) {
    // Ours: once the shard that would serve it without us has handed it over, and then only
    // updates stamped after that.
    const dds::ShardMask others = alive_ & ~bit(shard_);
    ok = after_start(stamp_s, wall_now_s) &&
         (others == 0 || handed_to_me(dds::shard_of(tag, others), stamp_s, wall_now_s));
  } else if (owner >= 0) {
    // A shard back whose tag was ours while it was gone: ours up to the hand-over stamp.
    const auto it = given_.find(owner);
    ok = it != given_.end() && it->second.took_over &&
         (it->second.pending || (stamp_s > 0.0 && stamp_s <= it->second.stamp_s)) &&
         dds::shard_of(tag, alive_ & ~bit(owner)) == shard_;
  }
  if (ok && stamp_s > newest_served_s_) newest_served_s_ = stamp_s;
  return ok;
}

bool ShardHandover::update(dds::ShardMask alive, const std::map<int, Word>& heard, double wall_now_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  const dds::ShardMask before = alive_;
  alive_ = alive;
  bool changed = false;
  heard_ = bit(shard_);
  for (const auto& [k, w] : heard)
    if (k >= 0 && k < shards_) heard_ |= bit(k);
  double from = wall_now_s;  // a hand-over now: from the later of the clock and the newest stamp fixed
  if (newest_served_s_ > from && !dds::clock_set_back(newest_served_s_, wall_now_s)) from = newest_served_s_;
  for (const auto& [k, w] : heard) {
    if (k == shard_ || k < 0 || k >= shards_ || w.incarnation == 0) continue;
    auto it = given_.find(k);
    if (it == given_.end() || it->second.incarnation != w.incarnation) {
      // A start or a restart that this shard hears first now.
      Given g;
      g.incarnation = w.incarnation;
      g.took_over = (before & bit(k)) == 0;
      g.pending = g.took_over;
      it = given_.insert_or_assign(k, g).first;
      changed = true;
    }
    // Its tags were ours: handed over at once once it hears us (its word could not reach it
    // before); until then we keep serving them.
    Given& g = it->second;
    if (g.pending && (w.heard & bit(shard_)) != 0) {
      g.pending = false;
      g.stamp_s = from + kLead;
      changed = true;
    }
  }
  for (auto it = given_.begin(); it != given_.end();) {
    if (heard.count(it->first) != 0) {
      ++it;
      continue;
    }
    it = given_.erase(it);  // gone: it will be handed its tags anew when it is heard again
    changed = true;
  }
  received_.clear();
  for (const auto& [k, w] : heard) {
    if (k == shard_) continue;
    if (w.incarnation == 0) {
      received_[k] = 0.0;  // a shard that hands nothing over: ours at once, as before
      continue;
    }
    const auto h = w.handed_over.find(shard_);
    if (h != w.handed_over.end()) {
      // To this incarnation: from its stamp on (< 0: not yet, it waits to be heard). To an
      // earlier one: not yet to this one.
      if (h->second.incarnation == incarnation_ && h->second.stamp_s >= 0.0) received_[k] = h->second.stamp_s;
    } else if ((w.alive & bit(shard_)) != 0) {
      received_[k] = 0.0;  // it counts us alive unheard (its grace): it never served our tags
    }
  }
  return changed;
}

ShardHandover::Word ShardHandover::word() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Word w;
  w.incarnation = incarnation_;
  w.alive = alive_;
  w.heard = heard_;
  // What it had not taken it never served: handed over from the start (stamp 0).
  // Not yet heard by it: -1.
  for (const auto& [k, g] : given_)
    w.handed_over[k] = {g.incarnation, g.pending ? -1.0 : g.took_over ? g.stamp_s : 0.0};
  return w;
}

dds::ShardMask ShardHandover::alive() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return alive_;
}

dds::ShardMask ShardHandover::filter_view(double wall_now_s) const {
  std::lock_guard<std::mutex> lock(mutex_);
  dds::ShardMask m = alive_;
  for (const auto& [k, g] : given_)
    if (g.took_over &&
        (g.pending || (wall_now_s < g.stamp_s + kFilterDelay && !dds::clock_set_back(g.stamp_s, wall_now_s))))
      m &= ~bit(k);
  return m;
}

dds::ShardMask ShardHandover::awaited() const {
  std::lock_guard<std::mutex> lock(mutex_);
  dds::ShardMask m = alive_ & ~bit(shard_);
  for (const auto& [k, stamp] : received_) m &= ~bit(k);
  return m;
}

std::map<int, double> ShardHandover::received() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return received_;
}

}  // namespace uwb::localizer_node
