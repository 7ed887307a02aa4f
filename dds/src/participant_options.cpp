#include "uwb/config/deployment.hpp"
#include "uwb/dds/participant.hpp"

namespace uwb::dds {

ParticipantOptions participant_options(const config::Deployment& deployment, const std::string& name) {
  ParticipantOptions o;
  o.domain_id = config::effective_domain_id(deployment);
  o.name = name;
  o.profiles_file = deployment.qos_profiles;
  o.participant_profile = deployment.participant_profile;
  if (deployment.security) o.security = config::security_files(*deployment.security, name);
  return o;
}

}  // namespace uwb::dds
