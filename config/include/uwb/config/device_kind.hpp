// The protocol a device speaks and the role it has, as the deployment file's `devices:` names
// them (devices[].protocol, devices[].role). The deployment's vocabulary, so it lives here, in the
// lowest layer: the bridge names these enums in its own namespace; config/ includes nothing above
// it. Header-only and free of yaml-cpp, so the bridge's parsers (and their fuzzers) need only the
// header folder (target uwb::config_vocabulary).
#pragma once

namespace uwb::config {

enum class Protocol { TiersAutocal, PansShell, PansTlv };
enum class DeviceRole { Anchor, Tag };

// "tiers-autocal", "pans-shell", "pans-tlv"; "anchor", "tag".
constexpr const char* to_string(Protocol p) {
  switch (p) {
    case Protocol::TiersAutocal: return "tiers-autocal";
    case Protocol::PansShell: return "pans-shell";
    case Protocol::PansTlv: return "pans-tlv";
  }
  return "?";
}
constexpr const char* to_string(DeviceRole r) { return r == DeviceRole::Anchor ? "anchor" : "tag"; }

}  // namespace uwb::config
