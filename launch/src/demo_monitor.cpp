#include "uwb/launch/demo_monitor.hpp"

#include <chrono>
#include <cmath>

#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationCommandPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationStatusPubSubTypes.h>
#include <uwb_msgs/msg/TagFixPubSubTypes.h>

#include "uwb/dds/convert.hpp"
#include "uwb/dds/participant.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/stamp.hpp"

namespace uwb::launch {
namespace {
namespace msg = uwb_msgs::msg;

using dds::wall_now_s;
}  // namespace

struct DemoMonitor::Impl {
  explicit Impl(const config::Deployment& d)
      : participant(dds::participant_options(d, "uwb_launch")),
        maps(participant, dds::kAnchors,
             [this](const msg::AnchorMap& m) {
               SeenMap s;
               s.received = wall_now_s();
               s.stamp = dds::to_seconds(m.header().stamp());
               s.calibration_id = m.calibration_id();
               s.request_id = m.request_id();
               s.residual_rms = m.residual_rms();
               for (const auto& a : m.anchors()) {
                 const Eigen::Matrix3d cov = dds::from_row_major(a.covariance());
                 s.anchors.push_back({a.id(), dds::to_vector(a.position()),
                                      cov.diagonal().cwiseMax(0.0).cwiseSqrt()});
               }
               std::lock_guard<std::mutex> l(mutex);
               log.maps.push_back(std::move(s));
             }),
        fixes(participant, dds::kTags,
              [this](const msg::TagFix& f) {
                SeenFix s;
                s.received = wall_now_s();
                s.stamp = dds::to_seconds(f.header().stamp());
                s.tag = f.tag();
                s.position = dds::to_vector(f.position());
                s.calibration_id = f.calibration_id();
                s.anchors_used = f.anchors_used();
                s.residual_rms = f.residual_rms();
                std::lock_guard<std::mutex> l(mutex);
                log.fixes.push_back(s);
              }),
        statuses(participant, dds::kCalibrationStatusLog,
                 [this](const msg::CalibrationStatus& st) {
                   SeenStatus s{wall_now_s(), dds::to_seconds(st.header().stamp()), st.request_id(), st.state(),
                                st.progress(), st.message()};
                   std::lock_guard<std::mutex> l(mutex);
                   log.statuses.push_back(std::move(s));
                 }),
        commands(participant, dds::kCalibrationCommand, [this](const msg::CalibrationCommand& c) {
          SeenCommand s{wall_now_s(), dds::to_seconds(c.header().stamp()), c.command(), c.request_id()};
          std::lock_guard<std::mutex> l(mutex);
          log.commands.push_back(s);
        }) {}

  mutable std::mutex mutex;
  MonitorLog log;
  dds::Participant participant;
  dds::Reader<msg::AnchorMapPubSubType> maps;
  dds::Reader<msg::TagFixPubSubType> fixes;
  dds::Reader<msg::CalibrationStatusPubSubType> statuses;
  dds::Reader<msg::CalibrationCommandPubSubType> commands;
};

DemoMonitor::DemoMonitor(const config::Deployment& deployment) : impl_(std::make_unique<Impl>(deployment)) {}
DemoMonitor::~DemoMonitor() = default;

MonitorLog DemoMonitor::snapshot() const {
  std::lock_guard<std::mutex> l(impl_->mutex);
  return impl_->log;
}

}  // namespace uwb::launch
