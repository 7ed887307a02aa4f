// /diagnostics (diagnostic_msgs/msg/DiagnosticArray, the ROS 2 convention rqt_robot_monitor and the
// diagnostic aggregators read): each participant says once a second how it is doing.
//
// Diagnostic (diagnostic.hpp) is one DiagnosticStatus as plain data, so that what a node reports
// can be computed (and tested) without DDS; DiagnosticsPublisher asks its node for them once a
// period, on a thread of its own, and publishes them as one DiagnosticArray.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <diagnostic_msgs/msg/DiagnosticArrayPubSubTypes.h>

#include "uwb/dds/diagnostic.hpp"
#include "uwb/dds/writer.hpp"

namespace uwb::dds {

diagnostic_msgs::msg::DiagnosticArray to_diagnostic_array(const std::vector<Diagnostic>& entries,
                                                          const std::string& frame_id);
// Another node's report, back as plain data (each status with its values in their order).
std::vector<Diagnostic> from_diagnostic_array(const diagnostic_msgs::msg::DiagnosticArray& array);

class DiagnosticsPublisher {
 public:
  using Collect = std::function<std::vector<Diagnostic>()>;
  // `collect` is called on the publisher's thread; it must not block for long.
  DiagnosticsPublisher(Participant& participant, std::string frame_id, Collect collect,
                       std::chrono::milliseconds period = std::chrono::seconds(1));
  ~DiagnosticsPublisher();
  DiagnosticsPublisher(const DiagnosticsPublisher&) = delete;
  DiagnosticsPublisher& operator=(const DiagnosticsPublisher&) = delete;

 private:
  void run();

  Writer<diagnostic_msgs::msg::DiagnosticArrayPubSubType> writer_;
  const std::string frame_id_;
  const Collect collect_;
  const std::chrono::milliseconds period_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace uwb::dds
