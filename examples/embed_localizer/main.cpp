// embed_localizer: the application owns its DomainParticipant; the uwb-autocal localizer node
// attaches to it (creating and deleting only its own entities) and the application reads the
// fixes on its own reader.
//
//   embed_localizer --config deploy.yaml [--count N]
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <uwb_msgs/msg/TagFixPubSubTypes.h>

#include "uwb/config/deployment.hpp"
#include "uwb/dds/participant.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/localizer_node/localizer_node.hpp"

int main(int argc, char** argv) {
  std::string config;
  long count = 10;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--config") config = argv[i + 1];
    else if (key == "--count") count = std::strtol(argv[i + 1], nullptr, 10);
  }
  if (config.empty()) {
    std::fprintf(stderr, "usage: embed_localizer --config FILE [--count N]\n");
    return 2;
  }
  uwb::config::Deployment deployment;
  try {
    deployment = uwb::config::load_deployment(config);
  } catch (const uwb::config::ConfigError& e) {
    std::fprintf(stderr, "embed_localizer: %s\n", e.what());
    return 2;
  }

  // The application's own participant.
  namespace fdds = eprosima::fastdds::dds;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* app_participant =
      factory->create_participant(uwb::config::effective_domain_id(deployment), fdds::PARTICIPANT_QOS_DEFAULT);
  if (app_participant == nullptr) return 1;

  std::atomic<long> seen{0};
  {
    uwb::dds::Participant attached(app_participant);  // does not own it
    uwb::localizer_node::LocalizerNode localizer(attached, deployment);
    uwb::dds::Reader<uwb_msgs::msg::TagFixPubSubType> fixes(attached, uwb::dds::kTags, [&](const uwb_msgs::msg::TagFix& f) {
      std::printf("tag %04x: x %.3f y %.3f z %.3f (map %u, %u anchors)\n", f.tag(), f.position().x(),
                  f.position().y(), f.position().z(), f.calibration_id(), f.anchors_used());
      std::fflush(stdout);
      seen.fetch_add(1);
    });
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (seen.load() < count && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  // Our entities are gone; the application's participant is still the application's.
  factory->delete_participant(app_participant);
  return seen.load() >= count ? 0 : 1;
}
