#include "uwb/dds/diagnostics.hpp"

#include "uwb/dds/stamp.hpp"
#include "uwb/dds/topics.hpp"

namespace uwb::dds {

diagnostic_msgs::msg::DiagnosticArray to_diagnostic_array(const std::vector<Diagnostic>& entries,
                                                          const std::string& frame_id) {
  diagnostic_msgs::msg::DiagnosticArray out;
  out.header(make_header(frame_id));
  out.status().reserve(entries.size());
  for (const Diagnostic& d : entries) {
    diagnostic_msgs::msg::DiagnosticStatus s;
    s.level(d.level);
    s.name(d.name);
    s.message(d.message);
    s.hardware_id(d.hardware_id);
    for (const auto& [key, value] : d.values) {
      diagnostic_msgs::msg::KeyValue kv;
      kv.key(key);
      kv.value(value);
      s.values().push_back(std::move(kv));
    }
    out.status().push_back(std::move(s));
  }
  return out;
}

std::vector<Diagnostic> from_diagnostic_array(const diagnostic_msgs::msg::DiagnosticArray& array) {
  std::vector<Diagnostic> out;
  out.reserve(array.status().size());
  for (const auto& s : array.status()) {
    Diagnostic d;
    d.level = s.level();
    d.name = s.name();
    d.message = s.message();
    d.hardware_id = s.hardware_id();
    for (const auto& kv : s.values()) d.values.emplace_back(kv.key(), kv.value());
    out.push_back(std::move(d));
  }
  return out;
}

DiagnosticsPublisher::DiagnosticsPublisher(Participant& participant, std::string frame_id, Collect collect,
                                           std::chrono::milliseconds period)
    : writer_(participant, kDiagnostics), frame_id_(std::move(frame_id)), collect_(std::move(collect)),
      period_(period), thread_([this] { run(); }) {}

DiagnosticsPublisher::~DiagnosticsPublisher() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void DiagnosticsPublisher::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    lock.unlock();
    writer_.publish(to_diagnostic_array(collect_(), frame_id_));
    lock.lock();
    wake_.wait_for(lock, period_, [this] { return stopping_; });
  }
}

}  // namespace uwb::dds
