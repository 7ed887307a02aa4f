// The machine's floor for a hop between two processes: a message of `bytes` written into a pipe,
// read by a forked child blocked in read(), written back through a second pipe. No DDS at all:
// what is left is two wake-ups of a sleeping process (the same scheduler and, in a VM, the same
// idle-vCPU wake-up path every DDS hop pays). Must run before any DDS thread exists (it forks).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace uwb::bench {

// Round trips in µs, `samples` at `rate_hz`; nullopt with `why` on a system-call failure.
std::optional<std::vector<double>> pipe_round_trips(int samples, double rate_hz, std::size_t bytes, std::string& why);

}  // namespace uwb::bench
