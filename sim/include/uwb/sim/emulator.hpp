// uwb_sim's engine: one pseudo-terminal per device of the deployment, each linked at the
// device's port path and driven by an emulated firmware over the shared simulated world.
// Single-threaded event loop (run()); stop() and inject() may be called from anywhere.
//
// Control FIFO commands (one per line): "<fault> <port> [amount]" with fault garbage | truncate |
// vanish | stuck_tlv | hang and amount bytes, records or seconds (see fault.hpp); <port> is the
// device's port path or its file name.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "uwb/sim/clock.hpp"
#include "uwb/sim/fault.hpp"
#include "uwb/sim/scenario.hpp"
#include "uwb/sim/world.hpp"

namespace uwb::sim {

struct EmulatorOptions {
  std::filesystem::path control_fifo;      // empty = no control FIFO
  std::filesystem::path write_deployment;  // empty = none; rewritten when a device comes back
};

struct LinkInfo {
  std::string port;    // the deployment's port path (the symlink)
  std::string slave;   // the pty it points at, empty while the device is unplugged
  config::Protocol protocol = config::Protocol::TiersAutocal;
  config::Role role = config::Role::Anchor;
  uint16_t id = 0;
  bool initiator = false;  // the tiers-autocal device that answers 'S'
};

class Emulator {
 public:
  Emulator(Scenario scenario, EmulatorOptions options = {});
  ~Emulator();  // removes the links and the FIFO
  Emulator(const Emulator&) = delete;
  Emulator& operator=(const Emulator&) = delete;

  // Creates the ptys, links, FIFO and ground-truth file. Throws std::runtime_error.
  void open();
  // Runs until stop() or the configured steps/duration; then unplugs everything. Returns 0.
  // Throws std::runtime_error on an I/O failure it cannot recover from.
  int run();
  // Async-signal-safe.
  void stop() noexcept;
  // Applies a fault as soon as the loop wakes up (at_s is ignored). Thread-safe.
  void inject(const Fault& fault);

  std::vector<LinkInfo> links() const;  // thread-safe
  uint64_t steps_done() const { return steps_done_.load(); }
  const Scenario& scenario() const { return scenario_; }

 private:
  struct Device;

  void apply(const Fault& fault, TimePoint now);
  Device* find(const std::string& port);
  void plug(Device& d, TimePoint now);
  void write_deployment_file();
  void write_ground_truth();

  Scenario scenario_;
  EmulatorOptions options_;
  World world_;
  std::vector<std::unique_ptr<Device>> devices_;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> steps_done_{0};
  int wake_read_ = -1;
  int wake_write_ = -1;
  mutable std::mutex mutex_;          // guards injected_ and the link table
  std::vector<Fault> injected_;
  std::vector<LinkInfo> link_table_;
};

}  // namespace uwb::sim
