#include "message_format.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "uwb/dds/stamp.hpp"
#include "uwb/dds/status_text.hpp"

namespace uwb::ctl {
namespace {
namespace msg = uwb_msgs::msg;

std::string stamp_text(const builtin_interfaces::msg::Time& t) { return fmt::format("{:.3f}", dds::to_seconds(t)); }

// sqrt of the covariance's diagonal, sigma of x, y, z.
double sigma(const std::array<double, 9>& cov, int axis) { return std::sqrt(std::max(0.0, cov[static_cast<size_t>(4 * axis)])); }
}  // namespace

std::string format_status(const msg::CalibrationStatus& s) {
  std::string line = fmt::format("{} status request {} {} {}", stamp_text(s.header().stamp()), s.request_id(),
                                 dds::calibration_state_name(s.state()), dds::progress_bar_percent(s.progress(), 10));
  if (!s.message().empty()) line += " \"" + s.message() + "\"";
  return line;
}

std::string format_fix(const msg::TagFix& f) {
  return fmt::format("{} tag {:04x} x {:.3f} y {:.3f} z {:.3f} sigma {:.3f} {:.3f} {:.3f} map {} anchors {} residual {:.3f}",
                     stamp_text(f.header().stamp()), f.tag(), f.position().x(), f.position().y(), f.position().z(),
                     sigma(f.covariance(), 0), sigma(f.covariance(), 1), sigma(f.covariance(), 2), f.calibration_id(),
                     f.anchors_used(), f.residual_rms());
}

std::string format_ranges(const msg::RangeArray& r) {
  std::string line = fmt::format("{} ranges round {} n {}:", stamp_text(r.header().stamp()), r.round(), r.ranges().size());
  std::string stamps;  // the tags whose ranges carry a stamp of their own (a bridge's sample of several updates)
  int last_tag = -1;
  for (const auto& x : r.ranges()) {
    if (x.kind() == msg::Range_Constants::KIND_ANCHOR_TAG) {
      line += fmt::format(" {:04x}->{} {:.3f}", x.initiator(), x.responder(), x.distance());
      const bool own = x.stamp().sec() != 0 || x.stamp().nanosec() != 0;
      if (own && (x.stamp().sec() != r.header().stamp().sec() || x.stamp().nanosec() != r.header().stamp().nanosec()) &&
          x.initiator() != last_tag)
        stamps += fmt::format(" {:04x}@{}", x.initiator(), stamp_text(x.stamp()));
      last_tag = x.initiator();
    } else {
      line += fmt::format(" {}->{} {:.3f}", x.initiator(), x.responder(), x.distance());
    }
  }
  if (!stamps.empty()) line += " | stamps" + stamps;
  return line;
}

std::string format_map_line(const msg::AnchorMap& m) {
  std::string line = fmt::format("{} map {} (request {}) {} anchors residual {:.3f} m:", stamp_text(m.header().stamp()),
                                 m.calibration_id(), m.request_id(), m.anchors().size(), m.residual_rms());
  for (const auto& a : m.anchors())
    line += fmt::format(" {}=({:.3f}, {:.3f}, {:.3f}){}", a.id(), a.position().x(), a.position().y(), a.position().z(),
                        a.is_fixed() ? " fixed" : "");
  return line;
}

std::string format_map_table(const msg::AnchorMap& m) {
  std::string out = fmt::format("map {} (request {}), residual rms {:.3f} m, frame {}\n", m.calibration_id(),
                                m.request_id(), m.residual_rms(), m.header().frame_id());
  out += fmt::format("{:>6} {:>9} {:>9} {:>9} {:>8} {:>8} {:>8}\n", "id", "x m", "y m", "z m", "sx m", "sy m", "sz m");
  for (const auto& a : m.anchors())
    out += fmt::format("{:>6} {:>9.3f} {:>9.3f} {:>9.3f} {:>8.3f} {:>8.3f} {:>8.3f}{}\n", a.id(), a.position().x(),
                       a.position().y(), a.position().z(), sigma(a.covariance(), 0), sigma(a.covariance(), 1),
                       sigma(a.covariance(), 2), a.is_fixed() ? "  fixed" : "");
  return out;
}

}  // namespace uwb::ctl
