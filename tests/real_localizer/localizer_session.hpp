// The real uwb_localizer process over loopback DDS, fed a recorded run: started with a deployment
// file, given an anchor map, proven to answer (a probe tag's fix comes back), then every update
// published paced by the fixes that come back. Failures are returned as text for the test to
// assert on.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>
#include <uwb_msgs/msg/TagFixPubSubTypes.h>

#include "dds_replay.hpp"
#include "process.hpp"
#include "uwb/dds/participant.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/writer.hpp"

namespace uwb::real_data {

class LocalizerSession {
 public:
  static constexpr std::uint16_t kProbeTag = 0xfffe;  // not a tag of any run

  // Writes `deployment_yaml` (its domain_id must be `domain`) and starts uwb_localizer on it.
  LocalizerSession(const std::string& tag, const std::string& deployment_yaml, int domain, std::string network);
  ~LocalizerSession();

  // Publishes `map` and waits until a probe update (like `sample`, stamped before the run) is
  // fixed: the map taken and the whole path up. Empty when it is, else why not.
  std::string start(const uwb_msgs::msg::AnchorMap& map, TagUpdate sample);

  // Publishes every update of `run`, never more than 50 ahead of the fixes (the range reader
  // keeps 100 samples), then waits for a fix of each. Empty when all came back, else why not.
  std::string replay(const Run& run);

  std::map<FixKey, uwb_msgs::msg::TagFix> fixes() const;
  std::string output() const { return localizer_->output(); }
  int stop() { return localizer_->stop(); }

 private:
  std::size_t count() const;

  std::string network_;
  test::TempDir dir_;
  dds::Participant participant_;
  dds::Writer<uwb_msgs::msg::AnchorMapPubSubType> maps_;
  dds::Writer<uwb_msgs::msg::RangeArrayPubSubType> ranges_;
  mutable std::mutex mutex_;
  std::map<FixKey, uwb_msgs::msg::TagFix> fixes_;
  int probe_fixes_ = 0;
  dds::Reader<uwb_msgs::msg::TagFixPubSubType> reader_;
  std::unique_ptr<test::Process> localizer_;
};

}  // namespace uwb::real_data
