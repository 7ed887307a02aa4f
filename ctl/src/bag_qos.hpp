// Fast DDS writer QoS <-> the rmw QoS profiles rosbag2 keeps per topic (uwb/bag/qos_profile.hpp).
#pragma once

#include <string>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>

#include "uwb/bag/qos_profile.hpp"
#include "uwb/dds/participant.hpp"

namespace uwb::ctl {

// What a writer with this QoS offers, as rosbag2 writes it (rmw_fastrtps' mapping).
bag::QosProfile to_bag_qos(const eprosima::fastdds::dds::DataWriterQos& qos);
// Reliability, durability, history, deadline, lifespan and liveliness of `profile` onto `qos`;
// "system default" and "unknown" keep what `qos` has.
void apply_bag_qos(const bag::QosProfile& profile, eprosima::fastdds::dds::DataWriterQos& qos);
// The QoS of the XML writer profile `name` ("ranges_writer"). Throws std::runtime_error.
eprosima::fastdds::dds::DataWriterQos writer_qos_of_profile(dds::Participant& participant, const std::string& name);

}  // namespace uwb::ctl
