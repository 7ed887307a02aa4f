// DDS domain ids of the tests, one per test so that ctest -j runs them without crosstalk.
// Interop tests use 30-69 (tests/interop); integration tests 100-199, benches 91-99, listed here.
#pragma once

namespace uwb::test::domain {
inline constexpr int kDdsLayer = 100;
inline constexpr int kDdsLayerEnvProfile = 101;
inline constexpr int kLocalizerEndToEnd = 110;
inline constexpr int kLocalizerTwoAnchors = 111;
inline constexpr int kLocalizerNoMapYet = 112;
inline constexpr int kLocalizerRealRun = 113;  // tests/real_localizer/lias_dds_test.cpp (2-D)
inline constexpr int kLocalizerRealRun3d = 114;
inline constexpr int kTapedMapRealRun = 117;  // tests/real_localizer/lias_taped_dds_test.cpp
inline constexpr int kCalibratorEndToEnd = 120;
inline constexpr int kCalibratorStart = 121;
inline constexpr int kCalibratorStateFile = 122;
inline constexpr int kCalibratorRefusal = 123;
inline constexpr int kCalibratorRealRound = 124;  // tests/integration/calibrator_real_round_test.cpp
inline constexpr int kBridgeTiers = 130;
inline constexpr int kBridgePansShell = 131;
inline constexpr int kBridgePansTlv = 132;
inline constexpr int kBridgeReplug = 133;
inline constexpr int kDemoShort = 140;
inline constexpr int kLaunchSupervisor = 141;  // tests/integration/launch_*
inline constexpr int kCtl = 142;               // tests/integration/ctl_* (192: a domain with nothing on it)
inline constexpr int kBagRecordLive = 143;     // tests/bag/record_play_test.cpp: the live run, recorded
inline constexpr int kBagReplay = 144;         // ... and the bag played into a fresh calibrator and localizer
inline constexpr int kExecutables = 150;
inline constexpr int kInstall = 151;  // tests/install/CMakeLists.txt passes it
inline constexpr int kInProcess = 152;
inline constexpr int kThreeProcess = 153;
inline constexpr int kOdometry = 154;           // tests/integration/odometry_e2e_test.cpp
inline constexpr int kOdometryLocalizer = 155;
inline constexpr int kLocalizerShards = 156;          // tests/integration/localizer_shards_test.cpp
inline constexpr int kLocalizerShardsTakeover = 157;
// tests/deploy (shell scripts; tests/deploy/CMakeLists.txt passes these numbers)
inline constexpr int kDeploySeveralHostsMulticast = 180;
inline constexpr int kDeploySeveralHostsDiscoveryServer = 181;
inline constexpr int kDeployShmTrapSharedMemory = 182;
inline constexpr int kDeployShmTrapUdpOnly = 183;
inline constexpr int kDeployShmTrapDefault = 184;
inline constexpr int kDeployShmCheck = 185;  // 185-187: tests/deploy/shared_memory_check_test.cpp
inline constexpr int kDeployShardsOnHosts = 188;  // tests/deploy/shard_hosts_test.sh (189: its long run)
// tests/faults (170-179): bad input over DDS, kill -9 under the supervisor.
inline constexpr int kFaultsCalibratorInput = 170;
inline constexpr int kFaultsLocalizerInput = 171;
inline constexpr int kFaultsBridgeCommands = 172;
inline constexpr int kFaultsKill = 173;
inline constexpr int kFaultsCalibratorCommands = 174;
inline constexpr int kFaultsStateFile = 175;
inline constexpr int kSoak = 176;  // scripts/soak.py (make soak)
// bench/scale (bench range 91-99): bench_scale's default domain (make bench, make bench-load).
inline constexpr int kBenchScale = 97;
// tests/security (160-169): DDS Security.
inline constexpr int kSecurityPipeline = 160;
inline constexpr int kSecurityUnauthenticated = 161;
inline constexpr int kSecurityLocalizerCommand = 162;
inline constexpr int kSecurityCaptureOn = 163;
inline constexpr int kSecurityCaptureOff = 164;
// tests/interop/ros2_client_test (54-59; 30-53 and 60-69 are uwb_interop_test's formula in tests/interop).
inline constexpr int kRos2ClientCalibration = 54;
inline constexpr int kRos2ClientLocalization = 55;
inline constexpr int kRos2ClientQosMatching = 56;
inline constexpr int kRos2ClientDiagnostics = 57;  // tests/interop/ros2_diagnostics_test
inline constexpr int kRos2ClientTfAndMarkers = 58;  // /tf and /uwb/anchors/markers from the real processes
// bench/pipeline and bench/calibration (bench range 91-99): their default domains; the lever runs
// of scripts/bench.sh use kBenchPipelineLevers.
inline constexpr int kBenchPipeline = 91;
inline constexpr int kBenchCalibration = 92;
inline constexpr int kBenchCalibrationEmulated = 93;  // uwb_sim + uwb_bridge + uwb_calibrator
inline constexpr int kBenchPipelineLevers = 94;
// tests/integration/launch_isolation_test (190-199): START while the origin is unplugged, launches
// side by side and one after another.
inline constexpr int kOriginUnplugged = 190;
inline constexpr int kSideBySideA = 191;
inline constexpr int kSideBySideB = 192;
inline constexpr int kOneAfterAnother = 193;
// tests/real_localizer/tiers_dds_test.cpp (issue #25): TIERS robots as tags through uwb_localizer.
inline constexpr int kTiersTagsRealRun = 118;
}  // namespace uwb::test::domain
