// An emulated DWM1001 running Decawave PANS: the TLV API (the mode it boots in) and the UART
// shell (two '\r' within a second; `lec`/`les`/`lep` streams for a tag, `quit`, `reset`, `si`,
// `aurs`, `help`). pans-shell and pans-tlv devices are the same firmware: the deployment's
// protocol only says how the bridge talks to it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <uwb/config/deployment.hpp>

#include "uwb/sim/emulated_device.hpp"
#include "uwb/sim/pans_format.hpp"
#include "uwb/sim/world.hpp"

namespace uwb::sim {

// Which anchor positions a tag's PANS believes in (it was told them at set-up; anchors on moving
// robots make them stale — the reason this project exists).
enum class KnownAnchorPositions {
  Initial,     // the true positions at step 0, as if measured by hand at set-up (default)
  True,        // always the current true positions
  Configured,  // the deployment file's anchors[].position, (0,0,0) where it gives none
};
const char* to_string(KnownAnchorPositions k);
std::optional<KnownAnchorPositions> known_anchor_positions_from_string(std::string_view name);

struct PansSettings {
  std::size_t max_anchors = 4;     // PANS uses at most 4 (the nearest); 0 = all
  KnownAnchorPositions anchor_positions = KnownAnchorPositions::Initial;
  double stream_period_s = 0.1;    // lec/les/lep at 10 Hz (changed by `aurs`)
};

class PansDevice : public EmulatedDevice {
 public:
  // world_index: the tag's index in the world (role tag) or the anchor's (role anchor).
  // known_positions: per world anchor, the position PANS knows (ignored for True).
  PansDevice(ByteSink& out, World& world, config::Role role, uint16_t id, std::size_t world_index,
             PansSettings settings, std::vector<Eigen::Vector3d> known_positions);

  void boot(TimePoint now) override;
  void receive(std::string_view bytes, TimePoint now) override;
  void tick(TimePoint now) override;
  std::optional<TimePoint> next_deadline() const override;
  void set_stuck_in_tlv(bool stuck) override;

  bool in_shell() const { return mode_ == Mode::Shell; }
  bool streaming() const { return stream_ != Stream::None; }

  // A frame ends when the UART has been idle this long (the firmware uses ~763 us).
  static constexpr double kFrameIdleS = 0.002;
  // Both '\r' of the shell entry must come within this.
  static constexpr double kEnterWindowS = 1.0;

 private:
  enum class Mode { Tlv, Shell };
  enum class Stream { None, Lec, Les, Lep };

  void process_tlv(TimePoint now, bool idle);
  void handle_tlv(uint8_t type, std::string_view value, TimePoint now);
  void enter_shell();
  void shell_char(char c, TimePoint now);
  void execute(const std::string& line, TimePoint now);
  void toggle(Stream s, TimePoint now);
  void emit_update(TimePoint now);
  void print_info(const std::string& text, TimePoint now);

  // One measurement update: the anchors PANS would use (nearest max_anchors) and its fix.
  std::vector<PansAnchorRange> tag_update(std::size_t cap);
  PansFix fix_for(const std::vector<PansAnchorRange>& ranges);
  Eigen::Vector3d known_position(std::size_t anchor) const;

  World& world_;
  config::Role role_;
  uint16_t id_;
  std::size_t index_;
  PansSettings settings_;
  std::vector<Eigen::Vector3d> known_;

  Mode mode_ = Mode::Tlv;
  bool stuck_ = false;
  TimePoint boot_time_{};
  std::string tlv_buffer_;
  std::optional<TimePoint> frame_deadline_;
  std::optional<TimePoint> last_enter_;
  std::string line_;
  bool last_was_cr_ = false;
  Stream stream_ = Stream::None;
  TimePoint next_update_{};
  double period_s_ = 0.1;
  PansFix last_fix_;
};

}  // namespace uwb::sim
