// The protocol a device speaks and the role it has, as in the deployment file's `devices:`. One
// definition for the bridge and the deployment loader (uwb::config uses these): header-only, so
// that neither library needs the other to name a device kind.
#pragma once

namespace uwb::bridge {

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

}  // namespace uwb::bridge
