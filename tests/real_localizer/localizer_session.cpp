#include "localizer_session.hpp"

#include <chrono>
#include <thread>
#include <utility>

#include "uwb/dds/topics.hpp"

namespace uwb::real_data {
namespace {

using namespace std::chrono_literals;

dds::ParticipantOptions participant_options(int domain) {
  dds::ParticipantOptions po;
  po.domain_id = domain;
  po.name = "localizer_session";
  return po;
}

}  // namespace

LocalizerSession::LocalizerSession(const std::string& tag, const std::string& deployment_yaml, int domain,
                                   std::string network)
    : network_(std::move(network)),
      dir_(tag),
      participant_(participant_options(domain)),
      maps_(participant_, dds::kAnchors),
      ranges_(participant_, dds::kRanges),
      reader_(participant_, dds::kTags, [this](const uwb_msgs::msg::TagFix& f) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (f.tag() == kProbeTag) ++probe_fixes_;
        else fixes_[FixKey{f.tag(), f.header().stamp().sec(), f.header().stamp().nanosec()}] = f;
      }) {
  const std::string cfg = dir_.write("deploy.yaml", deployment_yaml);
  localizer_ = std::make_unique<test::Process>("uwb_localizer", std::vector<std::string>{"--config", cfg},
                                               dir_.file("localizer.log"),
                                               std::map<std::string, std::string>{{"ROS_DOMAIN_ID", std::to_string(domain)}});
}

LocalizerSession::~LocalizerSession() = default;

std::string LocalizerSession::start(const uwb_msgs::msg::AnchorMap& map, TagUpdate sample) {
  if (!maps_.publish(map)) return "the map was not published";
  if (!test::eventually([&] { return ranges_.matched_readers() > 0 && reader_.matched_writers() > 0; }, 10s))
    return "uwb_localizer never matched\n" + output();
  // Both ends matched is not yet the whole path: the localizer's TagFix writer may match this
  // reader later than this reader matched it, and fixes written before then never come back. A
  // probe tag, stamped before the run, is sent until one of its fixes arrives; that also proves
  // the map (transient local) has been taken.
  sample.tag = kProbeTag;
  sample.stamp_s -= 100.0;
  const bool answered = test::eventually(
      [&] {
        sample.stamp_s += 0.01;  // a new update each time (a repeated one is dropped), before the run
        ranges_.publish(ranges_of(sample, network_));
        std::this_thread::sleep_for(50ms);
        std::lock_guard<std::mutex> lock(mutex_);
        return probe_fixes_ > 0;
      },
      10s);
  return answered ? "" : "no fix of the probe tag\n" + output();
}

std::string LocalizerSession::replay(const Run& run) {
  std::size_t sent = 0;
  for (const TagUpdate& u : run.updates) {
    if (!ranges_.publish(ranges_of(u, network_))) return "update " + std::to_string(sent) + " not published";
    ++sent;
    if (sent > count() + 50 && !test::eventually([&] { return count() + 10 >= sent; }, 10s))
      return std::to_string(count()) + " fixes of " + std::to_string(sent) + " sent\n" + output();
    std::this_thread::sleep_for(300us);
  }
  if (!test::eventually([&] { return count() >= run.updates.size(); }, 20s))
    return std::to_string(count()) + " fixes of " + std::to_string(run.updates.size()) + "\n" + output();
  return "";
}

std::map<FixKey, uwb_msgs::msg::TagFix> LocalizerSession::fixes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return fixes_;
}

std::size_t LocalizerSession::count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return fixes_.size();
}

}  // namespace uwb::real_data
