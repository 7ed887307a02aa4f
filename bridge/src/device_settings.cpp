#include "uwb/bridge/device_settings.hpp"

#include <cmath>
#include <stdexcept>

#include "uwb/bridge/pans_shell_session.hpp"
#include "uwb/bridge/pans_tlv_session.hpp"
#include "uwb/bridge/tiers_session.hpp"

namespace uwb::bridge {

bool is_round_initiator(const DeviceSettings& s) {
  return s.protocol == Protocol::TiersAutocal && s.role == DeviceRole::Anchor && !s.anchor_ids.empty() &&
         s.id == s.anchor_ids.front();
}

std::unique_ptr<Session> make_session(const DeviceSettings& s) {
  if (!std::isfinite(s.correction.scale) || !std::isfinite(s.correction.offset) || s.correction.scale <= 0.0) {
    throw std::invalid_argument(s.port + ": range correction must be finite with a positive scale");
  }
  switch (s.protocol) {
    case Protocol::TiersAutocal:
      if (s.role != DeviceRole::Anchor) {
        throw std::invalid_argument(s.port + ": a tiers-autocal device is an anchor, not a tag");
      }
      return std::make_unique<TiersSession>(
          TiersSession::Config{s.anchor_ids, s.correction, s.samples_per_pair, s.round_timeout});
    case Protocol::PansShell: {
      PansShellSession::Config c;
      c.role = s.role;
      c.id = s.id;
      c.correction = s.correction;
      return std::make_unique<PansShellSession>(c);
    }
    case Protocol::PansTlv: {
      PansTlvSession::Config c;
      c.id = s.id;
      c.correction = s.correction;
      return std::make_unique<PansTlvSession>(c);
    }
  }
  throw std::invalid_argument(s.port + ": unknown protocol");
}

std::unique_ptr<DeviceRunner> make_runner(const DeviceSettings& s, ReopenBackoff backoff) {
  return std::make_unique<DeviceRunner>(PortSettings{s.port, s.baud}, make_session(s), backoff);
}

}  // namespace uwb::bridge
