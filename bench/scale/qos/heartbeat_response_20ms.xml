<?xml version="1.0" encoding="UTF-8"?>
<!-- A QoS variant for bench_scale's qos-profiles option (issue #27): the /uwb/ranges reader of
     qos/uwb_profiles.xml answering a heartbeat after 20 ms instead of Fast DDS's 5 ms, so that a
     localizer shard (which gets a GAP and a heartbeat for the samples of other shards) wakes and
     sends an ACKNACK less often per writer. Only this profile: the file is loaded first, so its
     name wins and every other profile is the built-in one. Measured in docs/performance.md
     (3 shards: no change). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_reader profile_name="ranges_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>100</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
      <times>
        <heartbeatResponseDelay>
          <sec>0</sec>
          <nanosec>20000000</nanosec>
        </heartbeatResponseDelay>
      </times>
    </data_reader>
  </profiles>
</dds>
