// What uwb_ctl's subcommands share: the domain and network to talk to, from --domain, --config
// and ROS_DOMAIN_ID.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

#include "uwb/dds/participant.hpp"

namespace uwb::ctl {

struct CtlOptions {
  std::string config;  // --config FILE (optional)
  int domain = -1;     // --domain N; -1 = from the file / ROS_DOMAIN_ID / 0
  std::string network = "net0";
  // With --config: the origin anchor's tiers-autocal port, when the file lists one; `calibrate`
  // then waits for that bridge's answer on /diagnostics too.
  std::optional<std::string> origin_port;
};

// A command line that asks for something impossible (a topic uwb_ctl does not know, a missing
// --config): one line and exit status 2, like a bad deployment file.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Participant options for uwb_ctl; throws config::ConfigError with a one-line reason.
dds::ParticipantOptions participant_options_for(CtlOptions& options);

}  // namespace uwb::ctl
