// uwb_ctl record BAG [--topics ...] [--duration S]: the uwb topics into a rosbag2 bag.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "bag_qos.hpp"
#include "bag_topics.hpp"
#include "bag_types.hpp"
#include "commands.hpp"
#include "uwb/app/cli.hpp"
#include "uwb/bag/bag_error.hpp"
#include "uwb/bag/bag_writer.hpp"

namespace uwb::ctl {
namespace {
using Clock = std::chrono::steady_clock;

int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// The bag, written from the readers' threads. The first error stops the recording (the main loop
// sees it), never the process.
class Recorder {
 public:
  explicit Recorder(const std::string& bag) : writer_(bag) {}

  int64_t add_topic(const BagTopic& topic, const std::string& offered_qos) {
    std::lock_guard<std::mutex> lock(mutex_);
    return writer_.add_topic(bag::TopicMetadata{topic.writer.ros_name, topic.ros_type, "cdr", offered_qos});
  }

  void write(int64_t topic, const std::vector<uint8_t>& cdr) {
    const int64_t stamp = now_ns();
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_.empty() || closed_) return;
    if (cdr.empty()) {
      error_ = "a sample of " + writer_.metadata().topics[static_cast<std::size_t>(topic - 1)].topic.name +
               " could not be serialized";
      return;
    }
    try {
      writer_.write(topic, stamp, cdr);
    } catch (const bag::BagError& e) {
      error_ = e.what();
    }
  }

  // Commits (close: for good); returns the first error so far, empty when none.
  std::string flush(bool close) {
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      if (close) {
        closed_ = true;
        writer_.close();
      } else if (error_.empty()) {
        writer_.flush();
      }
    } catch (const bag::BagError& e) {
      if (error_.empty()) error_ = e.what();
    }
    return error_;
  }

  bag::Metadata metadata() {
    std::lock_guard<std::mutex> lock(mutex_);
    return writer_.metadata();
  }

 private:
  std::mutex mutex_;
  bag::BagWriter writer_;
  std::string error_;
  bool closed_ = false;
};

std::vector<const BagTopic*> chosen_topics(const std::vector<std::string>& names) {
  std::vector<const BagTopic*> topics;
  if (names.empty())
    for (const BagTopic& t : bag_topics()) topics.push_back(&t);
  for (const std::string& name : names) {
    const BagTopic* t = find_bag_topic(name);
    if (t == nullptr) throw UsageError("record: unknown topic '" + name + "' (one of " + bag_topic_names() + ")");
    if (std::find(topics.begin(), topics.end(), t) == topics.end()) topics.push_back(t);
  }
  return topics;
}

// Until Ctrl-C, the duration, or an error; commits every second so the bag on disk stays whole.
std::string record_until_done(Recorder& recorder, double duration_s) {
  const auto start = Clock::now();
  const auto end = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(duration_s));
  auto next_flush = start + std::chrono::seconds(1);
  while (true) {
    const auto now = Clock::now();
    if (duration_s > 0 && now >= end) return {};
    auto slice = std::chrono::milliseconds(50);
    if (duration_s > 0) slice = std::min(slice, std::chrono::duration_cast<std::chrono::milliseconds>(end - now) +
                                                    std::chrono::milliseconds(1));
    if (!app::sleep_unless_stopped(slice)) return {};
    if (Clock::now() >= next_flush) {
      if (std::string error = recorder.flush(false); !error.empty()) return error;
      next_flush += std::chrono::seconds(1);
    }
  }
}

std::string summary(const bag::Metadata& m) {
  std::string line = fmt::format("recorded {} messages in {:.1f} s:", m.message_count, static_cast<double>(m.duration_ns) * 1e-9);
  for (const bag::TopicInformation& t : m.topics) line += fmt::format(" {} {}", t.topic.name, t.message_count);
  return line;
}

}  // namespace

int run_record(CtlOptions& options, const RecordOptions& r) {
  const std::vector<const BagTopic*> topics = chosen_topics(r.topics);
  const dds::ParticipantOptions po = participant_options_for(options);
  Recorder recorder(r.bag);
  dds::Participant participant(po);
  std::vector<std::shared_ptr<void>> readers;
  for (const BagTopic* t : topics) {
    const auto offered = to_bag_qos(writer_qos_of_profile(participant, std::string(t->writer.profile) + "_writer"));
    const int64_t id = recorder.add_topic(*t, bag::offered_qos_profiles_yaml({offered}));
    readers.push_back(find_message_type(t->ros_type)->record(
        participant, t->reader, [&recorder, id](const std::vector<uint8_t>& cdr) { recorder.write(id, cdr); }));
  }
  std::printf("recording %zu topics into %s on domain %d\n", topics.size(), r.bag.c_str(), po.domain_id);
  std::fflush(stdout);
  const std::string error = record_until_done(recorder, r.duration_s);
  readers.clear();  // no more samples
  const std::string close_error = recorder.flush(true);
  std::printf("%s: %s\n", r.bag.c_str(), summary(recorder.metadata()).c_str());
  if (!error.empty() || !close_error.empty()) {
    std::fprintf(stderr, "uwb_ctl: record: %s\n", (error.empty() ? close_error : error).c_str());
    return 1;
  }
  return 0;
}

}  // namespace uwb::ctl
