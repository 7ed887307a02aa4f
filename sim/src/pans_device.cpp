#include "uwb/sim/pans_device.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "uwb/sim/pans_position.hpp"

namespace uwb::sim {

const char* to_string(KnownAnchorPositions k) {
  switch (k) {
    case KnownAnchorPositions::Initial: return "initial";
    case KnownAnchorPositions::True: return "true";
    case KnownAnchorPositions::Configured: return "configured";
  }
  return "?";
}

std::optional<KnownAnchorPositions> known_anchor_positions_from_string(std::string_view name) {
  for (auto k : {KnownAnchorPositions::Initial, KnownAnchorPositions::True,
                 KnownAnchorPositions::Configured}) {
    if (name == to_string(k)) return k;
  }
  return std::nullopt;
}

namespace {
constexpr std::string_view kCrLf = "\r\n";
constexpr std::string_view kPrompt = "dwm> ";
constexpr const char* kBanner[] = {
    "",
    "DWM1001 TWR Real Time Location System (uwb_sim emulator)",
    "",
    "Help      :  ? or help",
    "",
};
constexpr const char* kHelp[] = {
    "Usage: <command> [arg0] [arg1]",
    "Build-in commands:",
    "?          help        quit       reset      si",
    "lec        les         lep        aurs",
};
}  // namespace

PansDevice::PansDevice(ByteSink& out, World& world, config::Role role, uint16_t id,
                       std::size_t world_index, PansSettings settings,
                       std::vector<Eigen::Vector3d> known_positions)
    : EmulatedDevice(out),
      world_(world),
      role_(role),
      id_(id),
      index_(world_index),
      settings_(settings),
      known_(std::move(known_positions)),
      period_s_(settings.stream_period_s) {}

void PansDevice::boot(TimePoint now) {
  mode_ = Mode::Tlv;
  boot_time_ = now;
  tlv_buffer_.clear();
  frame_deadline_.reset();
  last_enter_.reset();
  line_.clear();
  last_was_cr_ = false;
  stream_ = Stream::None;
  period_s_ = settings_.stream_period_s;
  last_fix_ = PansFix{};
  // PANS prints nothing at boot in TLV mode.
}

void PansDevice::set_stuck_in_tlv(bool stuck) {
  stuck_ = stuck;
  if (stuck && mode_ == Mode::Shell) {
    mode_ = Mode::Tlv;
    stream_ = Stream::None;
    line_.clear();
  }
}

void PansDevice::receive(std::string_view bytes, TimePoint now) {
  if (mode_ == Mode::Tlv) {
    tlv_buffer_.append(bytes.data(), bytes.size());
    process_tlv(now, false);
    return;
  }
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    shell_char(bytes[i], now);
    if (mode_ == Mode::Tlv) {  // quit or reset: the rest is for the TLV parser
      tlv_buffer_.append(bytes.substr(i + 1));
      process_tlv(now, false);
      return;
    }
  }
}

void PansDevice::process_tlv(TimePoint now, bool idle) {
  while (!tlv_buffer_.empty()) {
    if (tlv_buffer_[0] == '\r') {
      // Enter presses: the shell opens on the second within a second (unless stuck in TLV).
      std::size_t n = 0;
      while (n < tlv_buffer_.size() && tlv_buffer_[n] == '\r') ++n;
      tlv_buffer_.erase(0, n);
      if (stuck_) {
        out_.write_record(tlv_status(kTlvErrUnknown), "");
        continue;
      }
      bool enter = n >= 2;
      if (!enter && last_enter_ && now - *last_enter_ <= from_seconds(kEnterWindowS)) enter = true;
      if (!enter) {
        last_enter_ = now;
        continue;
      }
      last_enter_.reset();
      enter_shell();
      if (!tlv_buffer_.empty()) {
        const std::string rest = std::move(tlv_buffer_);
        tlv_buffer_.clear();
        receive(rest, now);
      }
      return;
    }
    if (tlv_buffer_.size() >= 2) {
      const auto type = static_cast<uint8_t>(tlv_buffer_[0]);
      const auto len = static_cast<uint8_t>(tlv_buffer_[1]);
      if (tlv_buffer_.size() >= 2u + len) {
        const std::string value = tlv_buffer_.substr(2, len);
        tlv_buffer_.erase(0, 2u + len);
        handle_tlv(type, value, now);
        if (mode_ != Mode::Tlv) return;
        continue;
      }
    }
    // An incomplete frame: wait for more bytes, or reject it once the line went idle.
    if (idle) {
      tlv_buffer_.clear();
      out_.write_record(tlv_status(kTlvErrUnknown), "");
      frame_deadline_.reset();
    } else {
      frame_deadline_ = now + from_seconds(kFrameIdleS);
    }
    return;
  }
  frame_deadline_.reset();
}

void PansDevice::handle_tlv(uint8_t type, std::string_view value, TimePoint now) {
  if (type == kTlvRequestLocGet && value.empty()) {
    std::string reply = tlv_status(kTlvOk);
    if (role_ == config::Role::Tag) {
      const std::size_t cap = settings_.max_anchors == 0
                                  ? kTlvMaxTagDistances
                                  : std::min(settings_.max_anchors, kTlvMaxTagDistances);
      const std::vector<PansAnchorRange> ranges = tag_update(cap);
      const PansFix fix = fix_for(ranges);
      reply += tlv_position(fix.position, fix.valid ? fix.quality : 0);
      reply += tlv_tag_distances(ranges);
    } else {
      reply += tlv_position(known_position(index_), 100);
      std::vector<PansNeighbour> neighbours;
      for (std::size_t j = 0; j < world_.anchor_count(); ++j) {
        if (j == index_) continue;
        if (const auto d = world_.anchor_range(index_, j)) {
          neighbours.push_back({world_.anchor_id(j), *d, 100});
        }
      }
      const std::size_t cap = settings_.max_anchors == 0
                                  ? kTlvMaxAnchorDistances
                                  : std::min(settings_.max_anchors, kTlvMaxAnchorDistances);
      if (neighbours.size() > cap) neighbours.resize(cap);
      reply += tlv_anchor_distances(neighbours);
    }
    out_.write_record(reply, "");
    return;
  }
  if (type == kTlvRequestPosGet && value.empty()) {
    const Eigen::Vector3d p = role_ == config::Role::Tag ? last_fix_.position : known_position(index_);
    const uint8_t q = role_ == config::Role::Tag ? (last_fix_.valid ? last_fix_.quality : 0) : 100;
    out_.write_record(tlv_status(kTlvOk) + tlv_position(p, q), "");
    return;
  }
  if (type == kTlvRequestReset && value.empty()) {
    out_.write_record(tlv_status(kTlvOk), "");
    boot(now);
    return;
  }
  out_.write_record(tlv_status(kTlvErrUnknown), "");
}

void PansDevice::enter_shell() {
  mode_ = Mode::Shell;
  line_.clear();
  last_was_cr_ = false;
  frame_deadline_.reset();
  for (const char* l : kBanner) out_.write_record(l, kCrLf);
  out_.write(kPrompt);
}

void PansDevice::shell_char(char c, TimePoint now) {
  if (c == '\n' && last_was_cr_) {  // the \n of a \r\n
    last_was_cr_ = false;
    return;
  }
  last_was_cr_ = c == '\r';
  if (c == '\r' || c == '\n') {
    out_.write(kCrLf);
    const std::string line = std::move(line_);
    line_.clear();
    execute(line, now);
    return;
  }
  if (c == '\b' || c == 0x7F) {
    if (!line_.empty()) {
      line_.pop_back();
      out_.write("\b \b");
    }
    return;
  }
  if (c >= 0x20 && c < 0x7F && line_.size() < 80) {
    line_.push_back(c);
    out_.write(std::string_view(&c, 1));  // the shell echoes what it is typed
  }
}

void PansDevice::execute(const std::string& line, TimePoint now) {
  std::istringstream words(line);
  std::string cmd;
  words >> cmd;
  if (cmd == "quit") {
    mode_ = Mode::Tlv;
    stream_ = Stream::None;
    return;
  }
  if (cmd == "reset") {
    boot(now);
    return;
  }
  if (cmd == "lec") toggle(Stream::Lec, now);
  else if (cmd == "les") toggle(Stream::Les, now);
  else if (cmd == "lep") toggle(Stream::Lep, now);
  else if (cmd == "?" || cmd == "help") {
    for (const char* l : kHelp) out_.write_record(l, kCrLf);
  } else if (cmd == "si") {
    char buf[96];
    std::snprintf(buf, sizeof buf, "sys: uwb_sim PANS emulator, node id %s",
                  format_id4(id_).c_str());
    print_info(buf, now);
    print_info(role_ == config::Role::Tag ? "mode: tn (act,twr,np,le)" : "mode: an (act,-,-)", now);
    std::snprintf(buf, sizeof buf, "upd rate: %.1f s", period_s_);
    print_info(buf, now);
  } else if (cmd == "aurs") {
    int active = 0;
    if (words >> active && active >= 1 && active <= 600) {
      period_s_ = 0.1 * active;
    } else {
      out_.write_record("aurs: invalid argument", kCrLf);
    }
  } else if (!cmd.empty()) {
    out_.write_record("Unknown command or invalid syntax", kCrLf);
  }
  out_.write(kPrompt);
}

void PansDevice::toggle(Stream s, TimePoint now) {
  if (stream_ == s) {
    stream_ = Stream::None;
    return;
  }
  stream_ = s;
  next_update_ = now + from_seconds(period_s_);
}

void PansDevice::print_info(const std::string& text, TimePoint now) {
  const double t = to_seconds(now - boot_time_);
  char stamp[32];
  std::snprintf(stamp, sizeof stamp, "[%010.3f INF] ", t);
  out_.write_record(std::string(stamp) + text, kCrLf);
}

void PansDevice::tick(TimePoint now) {
  if (frame_deadline_ && now >= *frame_deadline_) {
    frame_deadline_.reset();
    process_tlv(now, true);
  }
  if (stream_ != Stream::None && now >= next_update_) {
    emit_update(now);
    next_update_ += from_seconds(period_s_);
    if (next_update_ <= now) next_update_ = now + from_seconds(period_s_);  // fell behind
  }
}

std::optional<TimePoint> PansDevice::next_deadline() const {
  std::optional<TimePoint> t = frame_deadline_;
  if (stream_ != Stream::None && (!t || next_update_ < *t)) t = next_update_;
  return t;
}

void PansDevice::emit_update(TimePoint) {
  if (role_ != config::Role::Tag) return;  // an anchor computes no position
  const std::vector<PansAnchorRange> ranges = tag_update(settings_.max_anchors);
  const PansFix fix = fix_for(ranges);
  switch (stream_) {
    case Stream::Lec: out_.write_record(format_lec(ranges, fix), kCrLf); break;
    case Stream::Les:
      out_.write_record(format_les(ranges, fix, 2800 + 90 * static_cast<int>(ranges.size())), kCrLf);
      break;
    case Stream::Lep:
      if (fix.valid) out_.write_record(format_lep(fix), kCrLf);
      break;
    case Stream::None: break;
  }
}

Eigen::Vector3d PansDevice::known_position(std::size_t anchor) const {
  if (settings_.anchor_positions == KnownAnchorPositions::True) return world_.anchor_position(anchor);
  return anchor < known_.size() ? known_[anchor] : Eigen::Vector3d::Zero();
}

std::vector<PansAnchorRange> PansDevice::tag_update(std::size_t cap) {
  std::vector<TagRange> r = world_.tag_ranges(index_);
  r.erase(std::remove_if(r.begin(), r.end(), [](const TagRange& x) { return !x.valid; }), r.end());
  if (cap > 0 && r.size() > cap) {  // PANS ranges with the nearest anchors
    std::stable_sort(r.begin(), r.end(),
                     [](const TagRange& a, const TagRange& b) { return a.distance < b.distance; });
    r.resize(cap);
    std::sort(r.begin(), r.end(),
              [](const TagRange& a, const TagRange& b) { return a.anchor_index < b.anchor_index; });
  }
  std::vector<PansAnchorRange> out;
  out.reserve(r.size());
  for (const TagRange& x : r) out.push_back({x.anchor_id, known_position(x.anchor_index), x.distance});
  return out;
}

PansFix PansDevice::fix_for(const std::vector<PansAnchorRange>& ranges) {
  if (ranges.size() < 3) return PansFix{};
  Eigen::Vector3d guess = Eigen::Vector3d::Zero();
  if (last_fix_.valid) {
    guess = last_fix_.position;
  } else {
    for (const PansAnchorRange& r : ranges) guess += r.position;
    guess /= static_cast<double>(ranges.size());
  }
  const PansFix fix = estimate_pans_position(ranges, guess);
  if (fix.valid) last_fix_ = fix;
  return fix;
}

}  // namespace uwb::sim
