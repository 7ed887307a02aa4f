// uwb_ctl play BAG [--rate R] [--topics ...] [--loop]: a bag's messages published again at their
// recorded times (scaled) with their recorded QoS.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "bag_qos.hpp"
#include "bag_topics.hpp"
#include "bag_types.hpp"
#include "commands.hpp"
#include "uwb/app/cli.hpp"
#include "uwb/bag/bag_error.hpp"
#include "uwb/bag/bag_reader.hpp"

namespace uwb::ctl {
namespace {
using Clock = std::chrono::steady_clock;

struct PlayTopic {
  std::size_t index = 0;  // in the bag's topics
  const MessageType* type = nullptr;
  std::unique_ptr<CdrPublisher> writer;
};

struct Tally {
  uint64_t published = 0;
  uint64_t not_sent = 0;
};

std::string listed(const bag::BagReader& reader) {
  std::string names;
  for (const bag::TopicMetadata& t : reader.topics()) names += (names.empty() ? "" : ", ") + t.name;
  return names.empty() ? "none" : names;
}

// The topics to play (all, or the named ones), each of a type uwb_ctl knows, in CDR.
std::vector<PlayTopic> playable_topics(const bag::BagReader& reader, const std::vector<std::string>& names) {
  std::vector<std::size_t> indices;
  for (const std::string& name : names) {
    const auto i = reader.find_topic(name);
    if (!i) throw bag::BagError(reader.name() + ": no topic " + name + " (it has " + listed(reader) + ")");
    if (std::find(indices.begin(), indices.end(), *i) == indices.end()) indices.push_back(*i);
  }
  if (names.empty())
    for (std::size_t i = 0; i < reader.topics().size(); ++i) indices.push_back(i);
  std::vector<PlayTopic> topics;
  for (std::size_t i : indices) {
    const bag::TopicMetadata& t = reader.topics()[i];
    const MessageType* type = find_message_type(t.type);
    if (type == nullptr)
      throw bag::BagError(reader.name() + ": topic " + t.name + " has type " + t.type +
                          ", which uwb_ctl cannot play (it plays " + message_type_names() + "; --topics picks topics)");
    if (t.serialization_format != "cdr")
      throw bag::BagError(reader.name() + ": topic " + t.name + " is serialized as '" + t.serialization_format +
                          "', not cdr");
    topics.push_back(PlayTopic{i, type, nullptr});
  }
  return topics;
}

// Slot in `topics` of each of the bag's topics (-1: not played).
std::vector<int> slots_of(const bag::BagReader& reader, const std::vector<PlayTopic>& topics) {
  std::vector<int> slot(reader.topics().size(), -1);
  for (std::size_t s = 0; s < topics.size(); ++s) slot[topics[s].index] = static_cast<int>(s);
  return slot;
}

std::vector<std::size_t> indices_of(const std::vector<PlayTopic>& topics) {
  std::vector<std::size_t> indices;
  for (const PlayTopic& t : topics) indices.push_back(t.index);
  return indices;
}

// Reads the bag once before anything is published: the files must hold what metadata.yaml says
// and every message must decode. Returns the number of messages and their time span (ns).
std::pair<uint64_t, int64_t> check_messages(bag::BagReader& reader, const std::vector<PlayTopic>& topics) {
  reader.check_counts();
  const std::vector<int> slot = slots_of(reader, topics);
  reader.select(indices_of(topics));
  bag::BagMessage m;
  uint64_t n = 0;
  std::optional<int64_t> first;
  int64_t last = 0;
  while (reader.next(m)) {
    const bag::TopicMetadata& t = reader.topics()[m.topic];
    if (!topics[static_cast<std::size_t>(slot[m.topic])].type->valid(m.data))
      throw bag::BagError(reader.name() + ": topic " + t.name + ": message " + std::to_string(n + 1) + " (" +
                          std::to_string(m.data.size()) + " bytes) is not a whole " + t.type +
                          ": the bag is truncated or damaged");
    if (!first) first = m.timestamp_ns;
    last = m.timestamp_ns;
    ++n;
  }
  return {n, first ? last - *first : 0};
}

// Each topic's writer: the contract's writer profile when it is one of ours, under the QoS the
// bag recorded (the first publisher's profile).
void create_writers(dds::Participant& participant, const bag::BagReader& reader, std::vector<PlayTopic>& topics) {
  for (PlayTopic& p : topics) {
    const bag::TopicMetadata& t = reader.topics()[p.index];
    const auto profiles = bag::parse_offered_qos_profiles(t.offered_qos_profiles, reader.name() + ": topic " + t.name);
    const BagTopic* ours = find_bag_topic(t.name);
    const std::string profile = ours != nullptr && t.name == ours->writer.ros_name ? ours->writer.profile : "";
    // A topic that is not ours and has no recorded QoS gets ROS 2's default (bag::QosProfile's).
    const bag::QosProfile recorded = profiles.empty() ? bag::QosProfile{} : profiles.front();
    const bool apply = !profiles.empty() || profile.empty();
    p.writer = p.type->publisher(participant, t.name, profile, [&](eprosima::fastdds::dds::DataWriterQos& q) {
      q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
      // Frequent heartbeats: the readers acknowledge the last messages soon after they went out,
      // so play can end without dropping them (Fast DDS's default period is 3 s).
      q.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100'000'000);
      if (apply) apply_bag_qos(recorded, q);
    });
  }
}

// Until every writer has `readers` readers and their numbers held for 0.5 s, at most `wait_s`.
// A participant that joins is found by the others within one announcement period (Fast DDS: 3 s),
// so a reader may come later than the first: --readers says how many to wait for.
void wait_for_readers(const bag::BagReader& reader, const std::vector<PlayTopic>& topics, const PlayOptions& p) {
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(p.wait_s));
  std::vector<int> seen(topics.size(), -1);
  auto steady_since = Clock::now();
  while (Clock::now() < until) {
    bool all = true;
    for (std::size_t i = 0; i < topics.size(); ++i) {
      const int n = topics[i].writer->matched_readers();
      all = all && n >= p.readers;
      if (n != seen[i]) steady_since = Clock::now();
      seen[i] = n;
    }
    if (all && Clock::now() - steady_since >= std::chrono::milliseconds(500)) return;
    if (!app::sleep_unless_stopped(std::chrono::milliseconds(20))) return;
  }
  for (std::size_t i = 0; i < topics.size() && p.wait_s > 0; ++i)
    if (const int n = topics[i].writer->matched_readers(); n < p.readers)
      std::fprintf(stderr, "uwb_ctl: play: %d of %d readers of %s after %g s; playing anyway\n", n, p.readers,
                   reader.topics()[topics[i].index].name.c_str(), p.wait_s);
}

// Sleeps until `due`; false when a stop was requested.
bool sleep_until(Clock::time_point due) {
  for (auto now = Clock::now(); now < due; now = Clock::now()) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(due - now) + std::chrono::milliseconds(1);
    if (!app::sleep_unless_stopped(std::min(left, std::chrono::milliseconds(100)))) return false;
  }
  return !app::stop_requested();
}

// Publishes every selected message at its time since the first, divided by `rate`. False when stopped.
bool play_once(bag::BagReader& reader, std::vector<PlayTopic>& topics, double rate, Tally& tally) {
  const std::vector<int> slot = slots_of(reader, topics);
  reader.rewind();
  bag::BagMessage m;
  std::optional<int64_t> first;
  Clock::time_point start;
  while (reader.next(m)) {
    if (!first) {
      first = m.timestamp_ns;
      start = Clock::now();
    }
    const double offset_ns = static_cast<double>(m.timestamp_ns - *first) / rate;
    if (!sleep_until(start + std::chrono::nanoseconds(static_cast<int64_t>(offset_ns)))) return false;
    if (topics[static_cast<std::size_t>(slot[m.topic])].writer->publish(m.data))
      ++tally.published;
    else
      ++tally.not_sent;
  }
  return true;
}

}  // namespace

int run_play(CtlOptions& options, const PlayOptions& p) {
  bag::BagReader reader(p.bag);
  std::vector<PlayTopic> checked = playable_topics(reader, p.topics);
  const auto [count, span_ns] = check_messages(reader, checked);
  if (count == 0) {
    std::printf("%s: no messages to play\n", reader.name().c_str());
    return 0;
  }
  const dds::ParticipantOptions po = participant_options_for(options);
  dds::Participant participant(po);
  std::vector<PlayTopic> topics = std::move(checked);  // their writers go before the participant
  create_writers(participant, reader, topics);
  wait_for_readers(reader, topics, p);
  std::printf("playing %llu messages of %zu topics from %s (%.1f s at rate %g) on domain %d\n",
              static_cast<unsigned long long>(count), topics.size(), reader.name().c_str(),
              static_cast<double>(span_ns) * 1e-9, p.rate, po.domain_id);
  std::fflush(stdout);
  Tally tally;
  const auto start = Clock::now();
  while (play_once(reader, topics, p.rate, tally) && p.loop) {
  }
  for (PlayTopic& t : topics) t.writer->wait_for_acknowledgments(std::chrono::seconds(3));
  std::printf("played %llu messages in %.1f s\n", static_cast<unsigned long long>(tally.published),
              std::chrono::duration<double>(Clock::now() - start).count());
  if (tally.not_sent > 0) {
    std::fprintf(stderr, "uwb_ctl: play: %llu messages could not be sent\n",
                 static_cast<unsigned long long>(tally.not_sent));
    return 1;
  }
  return 0;
}

}  // namespace uwb::ctl
