<?xml version="1.0" encoding="UTF-8"?>
<!-- An operator's FASTRTPS_DEFAULT_PROFILES_FILE, for env_profile_test. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>operator_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="operator_default" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>7</sec></leaseDuration>
          </discovery_config>
        </builtin>
        <userTransports><transport_id>operator_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
    <data_writer profile_name="ranges_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>33</depth></historyQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
    </data_writer>
  </profiles>
</dds>
