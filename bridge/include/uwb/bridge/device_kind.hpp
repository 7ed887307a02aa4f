// The protocol a device speaks and the role it has, as in the deployment file's `devices:`.
#pragma once

namespace uwb::bridge {

enum class Protocol { TiersAutocal, PansShell, PansTlv };
enum class DeviceRole { Anchor, Tag };

// "tiers-autocal", "pans-shell", "pans-tlv"; "anchor", "tag".
const char* to_string(Protocol p);
const char* to_string(DeviceRole r);

}  // namespace uwb::bridge
