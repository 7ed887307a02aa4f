#include "ctl_options.hpp"

#include <cstdlib>

#include "uwb/config/deployment.hpp"

namespace uwb::ctl {

dds::ParticipantOptions participant_options_for(CtlOptions& o) {
  dds::ParticipantOptions p;
  if (!o.config.empty()) {
    const config::Deployment d = config::load_deployment(o.config);
    p = dds::participant_options(d, "uwb_ctl");
    o.network = d.network;
    for (const config::DeviceConfig& dev : d.devices)
      if (dev.role == config::Role::Anchor && dev.protocol == config::Protocol::TiersAutocal && !d.anchors.empty() &&
          dev.id == d.anchors.front().id)
        o.origin_port = dev.port;
  } else {
    p.name = "uwb_ctl";
    config::Deployment none;
    p.domain_id = config::effective_domain_id(none);  // ROS_DOMAIN_ID, else 0
  }
  if (o.domain >= 0) p.domain_id = o.domain;
  return p;
}

}  // namespace uwb::ctl
