#include "uwb/sim/emulator.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include "uwb/sim/control_fifo.hpp"
#include "uwb/sim/deployment_writer.hpp"
#include "uwb/sim/device_port.hpp"
#include "uwb/sim/ground_truth.hpp"
#include "uwb/sim/pans_device.hpp"
#include "uwb/sim/tiers_device.hpp"

namespace uwb::sim {

namespace fs = std::filesystem;

struct Emulator::Device {
  config::DeviceConfig config;
  bool initiator = false;
  std::unique_ptr<DevicePort> port;
  std::unique_ptr<EmulatedDevice> firmware;
  bool vanished = false;
  std::optional<TimePoint> replug_at;  // while vanished; none = gone for good
  std::optional<TimePoint> hung_until;
  std::optional<TimePoint> stuck_until;
};

struct Emulator::Impl {
  std::unique_ptr<ControlFifo> fifo;
  std::unique_ptr<GroundTruthWriter> truth;
  std::size_t next_fault = 0;
  TimePoint start{};
};

namespace {

std::vector<Eigen::Vector3d> known_positions(const Scenario& s) {
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < s.world.anchors.size(); ++i) {
    if (s.pans.anchor_positions == KnownAnchorPositions::Configured) {
      const auto& p = s.deployment.anchors.at(i).position;
      out.push_back(p ? *p : Eigen::Vector3d::Zero());
    } else {
      out.push_back(s.world.anchors[i].position);
    }
  }
  return out;
}

constexpr Duration kHostCheckPeriod = std::chrono::milliseconds(20);
constexpr Duration kTimerResolution = std::chrono::milliseconds(1);

double unix_time() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

Emulator::Emulator(Scenario scenario, EmulatorOptions options)
    : scenario_(std::move(scenario)), options_(std::move(options)), world_(scenario_.world),
      impl_(std::make_unique<Impl>()) {
  const auto& anchors = scenario_.deployment.anchors;
  const std::vector<Eigen::Vector3d> known = known_positions(scenario_);
  for (std::size_t i = 0; i < scenario_.deployment.devices.size(); ++i) {
    auto d = std::make_unique<Device>();
    d->config = scenario_.deployment.devices[i];
    d->port = std::make_unique<DevicePort>(d->config.port, derive_seed(scenario_.world.seed, 100 + i));
    if (d->config.protocol == config::Protocol::TiersAutocal) {
      d->initiator = !anchors.empty() && anchors.front().id == d->config.id;
      d->firmware = std::make_unique<TiersDevice>(*d->port, world_, d->initiator, scenario_.tiers);
    } else {
      const int index = d->config.role == config::Role::Tag ? world_.tag_index(d->config.id)
                                                            : world_.anchor_index(d->config.id);
      if (index < 0) {
        throw std::invalid_argument(std::string("device ") + d->config.port + ": " +
                                    config::to_string(d->config.role) + " " +
                                    std::to_string(d->config.id) + " is not in the world");
      }
      d->firmware = std::make_unique<PansDevice>(*d->port, world_, d->config.role, d->config.id,
                                                 static_cast<std::size_t>(index), scenario_.pans, known);
    }
    devices_.push_back(std::move(d));
  }
  const bool has_tiers = std::any_of(devices_.begin(), devices_.end(), [](const auto& d) {
    return d->config.protocol == config::Protocol::TiersAutocal;
  });
  const bool has_initiator = std::any_of(devices_.begin(), devices_.end(), [](const auto& d) { return d->initiator; });
  if (has_tiers && !has_initiator) {
    spdlog::warn("no tiers-autocal device for the first anchor: nobody will answer 'S'");
  }
  for (const auto& d : devices_) {
    link_table_.push_back({d->config.port, "", d->config.protocol, d->config.role, d->config.id, d->initiator});
  }
}

Emulator::~Emulator() {
  for (auto& d : devices_) d->port->unplug();
  impl_->fifo.reset();
  if (wake_read_ >= 0) ::close(wake_read_);
  if (wake_write_ >= 0) ::close(wake_write_);
}

void Emulator::open() {
  int p[2];
  if (::pipe2(p, O_NONBLOCK | O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  wake_read_ = p[0];
  wake_write_ = p[1];
  try {
    if (!options_.control_fifo.empty()) impl_->fifo = std::make_unique<ControlFifo>(options_.control_fifo);
    if (!scenario_.ground_truth.empty()) impl_->truth = std::make_unique<GroundTruthWriter>(scenario_.ground_truth);
    for (auto& d : devices_) d->port->plug();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (std::size_t i = 0; i < devices_.size(); ++i) link_table_[i].slave = devices_[i]->port->slave_path();
    }
    write_deployment_file();
  } catch (...) {
    for (auto& d : devices_) d->port->unplug();
    impl_->fifo.reset();
    throw;
  }
}

void Emulator::stop() noexcept {
  stop_.store(true);
  if (wake_write_ >= 0) {
    const char c = 's';
    [[maybe_unused]] const ssize_t n = ::write(wake_write_, &c, 1);
  }
}

void Emulator::inject(const Fault& fault) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    injected_.push_back(fault);
  }
  if (wake_write_ >= 0) {
    const char c = 'f';
    [[maybe_unused]] const ssize_t n = ::write(wake_write_, &c, 1);
  }
}

std::vector<LinkInfo> Emulator::links() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return link_table_;
}

Emulator::Device* Emulator::find(const std::string& port) {
  for (auto& d : devices_) {
    if (d->config.port == port) return d.get();
  }
  for (auto& d : devices_) {
    if (fs::path(d->config.port).filename() == port) return d.get();
  }
  return nullptr;
}

void Emulator::write_deployment_file() {
  if (options_.write_deployment.empty()) return;
  std::vector<std::string> ports;
  for (const auto& d : devices_) {
    const std::string slave = d->port->slave_path();
    ports.push_back(slave.empty() ? d->config.port : slave);
  }
  write_deployment_with_ports(scenario_.deployment, ports, options_.write_deployment);
}

void Emulator::write_ground_truth() {
  if (impl_->truth) impl_->truth->write(world_, unix_time());
}

void Emulator::plug(Device& d, TimePoint now) {
  d.port->plug();
  d.vanished = false;
  d.replug_at.reset();
  d.hung_until.reset();
  d.firmware->boot(now);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (std::size_t i = 0; i < devices_.size(); ++i) {
      if (devices_[i].get() == &d) link_table_[i].slave = d.port->slave_path();
    }
  }
  spdlog::info("{} is back: -> {}", d.config.port, d.port->slave_path());
  try {
    write_deployment_file();
  } catch (const std::exception& e) {
    spdlog::warn("{}", e.what());
  }
}

void Emulator::apply(const Fault& f, TimePoint now) {
  Device* d = find(f.port);
  if (d == nullptr) {
    spdlog::warn("fault {}: no device with port {}", to_string(f.kind), f.port);
    return;
  }
  spdlog::info("fault: {} on {} (count {}, {} s)", to_string(f.kind), d->config.port, f.count, f.duration_s);
  switch (f.kind) {
    case FaultKind::Garbage:
      d->port->inject_garbage(static_cast<std::size_t>(f.count));
      break;
    case FaultKind::Truncate:
      d->port->truncate_records(f.count);
      break;
    case FaultKind::Vanish: {
      if (d->port->plugged()) d->port->unplug();
      d->vanished = true;
      d->hung_until.reset();
      d->replug_at.reset();
      if (f.duration_s > 0.0) d->replug_at = now + from_seconds(f.duration_s);
      std::lock_guard<std::mutex> lock(mutex_);
      for (std::size_t i = 0; i < devices_.size(); ++i) {
        if (devices_[i].get() == d) link_table_[i].slave.clear();
      }
      break;
    }
    case FaultKind::StuckTlv:
      d->firmware->set_stuck_in_tlv(true);
      d->stuck_until = now + from_seconds(f.duration_s);
      break;
    case FaultKind::Hang:
      d->hung_until = now + from_seconds(f.duration_s);
      break;
  }
}

int Emulator::run() {
  if (wake_read_ < 0) throw std::runtime_error("Emulator::run() before open()");
  const TimePoint start = Clock::now();
  impl_->start = start;
  for (auto& d : devices_) d->firmware->boot(start);  // output waits for the host to connect
  write_ground_truth();
  const Duration step = from_seconds(scenario_.world.step_s);
  TimePoint next_step = start + step;
  std::optional<TimePoint> end;
  if (scenario_.duration_s > 0.0) end = start + from_seconds(scenario_.duration_s);
  const std::vector<Fault>& schedule = scenario_.faults;

  std::vector<pollfd> fds;
  std::vector<Device*> fd_device;
  TimePoint next_host_check = start;
  bool done = false;
  while (!stop_.load() && !done) {
    TimePoint now = Clock::now();
    while (impl_->next_fault < schedule.size() &&
           start + from_seconds(schedule[impl_->next_fault].at_s) <= now) {
      apply(schedule[impl_->next_fault++], now);
    }
    std::vector<Fault> injected;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      injected.swap(injected_);
    }
    for (const Fault& f : injected) apply(f, now);

    for (auto& d : devices_) {
      if (d->vanished && d->replug_at && now >= *d->replug_at) {
        try {
          plug(*d, now);
        } catch (const std::exception& e) {
          spdlog::error("{}: cannot come back: {} (retrying in 1 s)", d->config.port, e.what());
          d->replug_at = now + std::chrono::seconds(1);
        }
      }
      if (d->hung_until && now >= *d->hung_until) {
        d->hung_until.reset();
        d->firmware->boot(now);  // the watchdog resets it
      }
      if (d->stuck_until && now >= *d->stuck_until) {
        d->stuck_until.reset();
        d->firmware->set_stuck_in_tlv(false);
      }
    }

    while (now >= next_step) {
      world_.step();
      steps_done_.fetch_add(1);
      write_ground_truth();
      next_step += step;
      if (scenario_.steps > 0 && steps_done_.load() >= scenario_.steps) {
        done = true;
        break;
      }
    }
    if (done || (end && now >= *end)) break;

    // A port without a host is checked for one every 20 ms (a poll each: with a thousand devices,
    // checking every port on every pass would cost more than the firmware). A connected host's
    // hang-up shows as POLLHUP in the ppoll below.
    const bool check_hosts = now >= next_host_check;
    if (check_hosts) next_host_check = now + kHostCheckPeriod;
    bool waiting_for_host = false;
    for (auto& d : devices_) {
      if (!d->port->plugged()) continue;
      if (check_hosts && !d->port->connected()) d->port->refresh_connection();
      waiting_for_host = waiting_for_host || !d->port->connected();
      if (d->hung_until) continue;
      if (const auto t = d->firmware->next_deadline(); t && *t <= now) d->firmware->tick(now);
    }

    TimePoint wake = next_step;
    auto earlier = [&](std::optional<TimePoint> t) {
      if (t && *t < wake) wake = *t;
    };
    earlier(end);
    if (impl_->next_fault < schedule.size()) earlier(start + from_seconds(schedule[impl_->next_fault].at_s));
    for (const auto& d : devices_) {
      earlier(d->replug_at);
      earlier(d->hung_until);
      earlier(d->stuck_until);
      if (d->port->plugged() && !d->hung_until) earlier(d->firmware->next_deadline());
    }
    // Disconnected ports are polled for a host every 20 ms (a hung-up master is always readable).
    if (waiting_for_host) earlier(next_host_check);
    // Deadlines are served with a 1 ms timer resolution, like a firmware tick: many devices' streams
    // then share one wake-up instead of one pass over every device per deadline.
    Duration timeout = std::clamp<Duration>(wake - Clock::now(), kTimerResolution, std::chrono::milliseconds(250));

    fds.clear();
    fd_device.clear();
    fds.push_back({wake_read_, POLLIN, 0});
    fd_device.push_back(nullptr);
    if (impl_->fifo) {
      fds.push_back({impl_->fifo->fd(), POLLIN, 0});
      fd_device.push_back(nullptr);
    }
    for (auto& d : devices_) {
      if (d->port->plugged() && d->port->connected()) {
        fds.push_back({d->port->fd(), POLLIN, 0});
        fd_device.push_back(d.get());
      }
    }
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
    timespec ts{static_cast<time_t>(ns / 1000000000), static_cast<long>(ns % 1000000000)};
    const int rc = ::ppoll(fds.data(), fds.size(), &ts, nullptr);
    if (rc < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
    }
    if (rc == 0) continue;
    if (fds[0].revents & POLLIN) {
      char buf[64];
      while (::read(wake_read_, buf, sizeof buf) > 0) {
      }
    }
    if (impl_->fifo && (fds[1].revents & POLLIN)) {
      for (const std::string& line : impl_->fifo->read_lines()) {
        try {
          apply(parse_fault_command(line), Clock::now());
        } catch (const std::invalid_argument& e) {
          spdlog::warn("control: '{}': {}", line, e.what());
        }
      }
    }
    for (std::size_t i = 0; i < fds.size(); ++i) {
      Device* d = fd_device[i];
      if (d == nullptr || fds[i].revents == 0 || !d->port->plugged()) continue;
      if (fds[i].revents & POLLIN) {
        const std::string bytes = d->port->read_available();
        if (!bytes.empty() && !d->hung_until) d->firmware->receive(bytes, Clock::now());
      }
      if (fds[i].revents & (POLLHUP | POLLERR)) d->port->refresh_connection();
    }
  }
  for (auto& d : devices_) d->port->unplug();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& l : link_table_) l.slave.clear();
  }
  return 0;
}

}  // namespace uwb::sim
