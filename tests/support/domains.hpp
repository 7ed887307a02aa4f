// DDS domain ids of the tests, one per test so that ctest -j runs them without crosstalk.
// Interop tests use 30-90 (tests/interop); integration tests use 100-199 listed here.
#pragma once

namespace uwb::test::domain {
inline constexpr int kDdsLayer = 100;
inline constexpr int kDdsLayerEnvProfile = 101;
inline constexpr int kLocalizerEndToEnd = 110;
inline constexpr int kLocalizerTwoAnchors = 111;
inline constexpr int kLocalizerNoMapYet = 112;
inline constexpr int kCalibratorEndToEnd = 120;
inline constexpr int kCalibratorStart = 121;
inline constexpr int kCalibratorStateFile = 122;
inline constexpr int kCalibratorRefusal = 123;
inline constexpr int kBridgeTiers = 130;
inline constexpr int kBridgePansShell = 131;
inline constexpr int kBridgePansTlv = 132;
inline constexpr int kBridgeReplug = 133;
inline constexpr int kDemoShort = 140;
inline constexpr int kLaunchSupervisor = 141;  // tests/integration/launch_*
inline constexpr int kCtl = 142;               // tests/integration/ctl_* (192: a domain with nothing on it)
inline constexpr int kExecutables = 150;
inline constexpr int kInstall = 151;  // tests/install/CMakeLists.txt passes it
inline constexpr int kInProcess = 152;
inline constexpr int kThreeProcess = 153;
}  // namespace uwb::test::domain
