#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>

#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationStatusPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>
#include <uwb_msgs/msg/TagFixPubSubTypes.h>

#include "commands.hpp"
#include "message_format.hpp"
#include "uwb/app/cli.hpp"
#include "uwb/dds/reader.hpp"

namespace uwb::ctl {
namespace {
namespace msg = uwb_msgs::msg;

// Prints samples one line each, up to `limit` (0 = no limit), from the readers' threads.
class Printer {
 public:
  explicit Printer(long limit) : limit_(limit) {}
  void print(const std::string& line) {
    std::lock_guard<std::mutex> l(mutex_);
    if (limit_ > 0 && printed_ >= limit_) return;
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
    ++printed_;
  }
  bool full() {
    std::lock_guard<std::mutex> l(mutex_);
    return limit_ > 0 && printed_ >= limit_;
  }
  long printed() {
    std::lock_guard<std::mutex> l(mutex_);
    return printed_;
  }

 private:
  std::mutex mutex_;
  long limit_;
  long printed_ = 0;
};

template <typename T, typename F>
std::shared_ptr<void> make_reader(dds::Participant& p, const dds::TopicSpec& spec, Printer& out, F format) {
  return std::make_shared<dds::Reader<T>>(p, spec, [&out, format](const typename T::type& m) { out.print(format(m)); });
}

}  // namespace

int run_echo(CtlOptions& options, const EchoOptions& e) {
  const dds::ParticipantOptions po = participant_options_for(options);
  dds::Participant participant(po);
  Printer out(e.count);
  std::shared_ptr<void> reader;
  if (e.topic == "anchors")
    reader = make_reader<msg::AnchorMapPubSubType>(participant, dds::kAnchors, out, format_map_line);
  else if (e.topic == "tags")
    reader = make_reader<msg::TagFixPubSubType>(participant, dds::kTags, out, format_fix);
  else if (e.topic == "ranges")
    reader = make_reader<msg::RangeArrayPubSubType>(participant, dds::kRanges, out, format_ranges);
  else if (e.topic == "status")
    reader = make_reader<msg::CalibrationStatusPubSubType>(participant, dds::kCalibrationStatusLog, out, format_status);
  else {
    std::fprintf(stderr, "uwb_ctl: echo: unknown topic '%s' (anchors, tags, ranges or status)\n", e.topic.c_str());
    return 2;
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<long>(e.timeout_s * 1000));
  while (!out.full()) {
    if (e.timeout_s > 0 && std::chrono::steady_clock::now() >= deadline) {
      reader.reset();
      std::fprintf(stderr, "uwb_ctl: echo %s: %ld of %ld samples within %.1f s\n", e.topic.c_str(), out.printed(),
                   e.count, e.timeout_s);
      return 1;
    }
    if (!app::sleep_unless_stopped(std::chrono::milliseconds(20))) break;
  }
  reader.reset();
  return 0;
}

}  // namespace uwb::ctl
