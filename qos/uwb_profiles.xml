<?xml version="1.0" encoding="UTF-8"?>
<!--
  uwb-autocal Fast DDS 2.9 XML profiles (docs/interfaces.md, DDS topics).

  Every participant creates its entities from these profiles by name, so QoS can be changed
  without a rebuild: copy this file, edit it, and name the copy in the deployment file's
  `qos_profiles:` key (or in FASTRTPS_DEFAULT_PROFILES_FILE).

  Participant profiles:
    uwb_participant     UDPv4 only (same host and across hosts): used when no profile is named. The
                        default participant profile (is_default_profile) of FASTRTPS_DEFAULT_PROFILES_FILE
                        applies instead when there is one. No shared memory by default, because Fast DDS
                        2.9's shared-memory transport does not survive a participant killed with kill -9:
                        its restarted process opens the same port number anew while every peer that had
                        written to the old port keeps writing to the old segment, so the new process
                        discovers the others and then receives nothing from them (tests/faults kill test).
    udp_only            UDPv4 only, by name (the same as uwb_participant; deployment files and the
                        container image name it)
    shared_memory       shared memory + UDPv4, Fast DDS's own default: fewer copies on one host, at the
                        price above (a process restarted after a crash may stay deaf until its peers
                        restart too) and of containers that share a network but not /dev/shm (Fast DDS
                        2.9 then sends endpoint discovery and data through shared memory the peer cannot
                        see, so nothing matches; our participants log a warning naming udp_only)
    localhost_only      UDPv4 on 127.0.0.1 only: what ROS_LOCALHOST_ONLY=1 selects, so
                        loopback-only ROS 2 nodes (which drop non-loopback locators) reach us
    discovery_client    client of a Fast DDS Discovery Server on this host (127.0.0.1:11811), UDPv4 only.
                        For a server elsewhere, set ROS_DISCOVERY_SERVER=<ip>:<port> instead: Fast DDS 2.9
                        then makes clients of participants of the other profiles (SIMPLE discovery; seen
                        with uwb_participant and udp_only, tests/deploy), but it does not change the
                        127.0.0.1 of this one
  Choose one with the deployment file's `participant_profile:` key or UWB_PARTICIPANT_PROFILE.
  Topic profiles: <topic>_writer and <topic>_reader. Writers are all RELIABLE so both reliable
  and best-effort readers match; durability and history are the contract's.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>uwb_udpv4</transport_id>
        <type>UDPv4</type>
        <!-- 4 MiB socket buffers (the kernel caps them at net.core.rmem_max / wmem_max; nothing
             fails when it is lower): bursts of 10 000 updates a second without shared memory
             (docs/performance/load.md) -->
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>uwb_udpv4_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>uwb_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="uwb_participant">
      <rtps>
        <name>uwb</name>
        <userTransports>
          <transport_id>uwb_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <participant profile_name="udp_only">
      <rtps>
        <name>uwb</name>
        <userTransports>
          <transport_id>uwb_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <participant profile_name="shared_memory">
      <rtps>
        <name>uwb</name>
        <userTransports>
          <transport_id>uwb_shm</transport_id>
          <transport_id>uwb_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <participant profile_name="localhost_only">
      <rtps>
        <name>uwb</name>
        <userTransports>
          <transport_id>uwb_udpv4_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <participant profile_name="discovery_client">
      <rtps>
        <name>uwb</name>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>127.0.0.1</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>uwb_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- /uwb/ranges: volatile, keep last 100 -->
    <data_writer profile_name="ranges_writer">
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
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
      <!-- NACK suppression 5 ms (Fast DDS: 0), on the high-rate writers. Fast DDS 2.9 re-arms each
           reliable reader's suppression timer with every sample sent; at 0 it has fired before the
           next one, so every sample woke the writer's event thread and contended for the writer's
           lock: a third of uwb_localizer's CPU at 10 000 fixes a second (docs/performance.md).
           Armed for 5 ms, it wakes at most 200 times a second per reader; a NACK for a sample sent
           within it waits for the next heartbeat's answer, a few milliseconds. -->
      <times>
        <nackSupressionDuration>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </nackSupressionDuration>
      </times>
    </data_writer>
    <!-- /uwb/ranges: volatile, keep last 100 -->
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
    </data_reader>
    <!-- /uwb/calibration/command: volatile, keep last 10 -->
    <data_writer profile_name="calibration_command_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>10</depth>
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
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <!-- /uwb/calibration/command: volatile, keep last 10 -->
    <data_reader profile_name="calibration_command_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>10</depth>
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
    </data_reader>
    <!-- /uwb/calibration/status: transient local, keep last 1 -->
    <data_writer profile_name="calibration_status_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
      <!-- Late joiners (ros2 topic echo with transient local) get the map at the next
           heartbeat: 200 ms instead of Fast DDS's default 3 s. -->
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>200000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <!-- /uwb/calibration/status: transient local, keep last 1 -->
    <data_reader profile_name="calibration_status_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>

    <!-- /uwb/calibration/status for monitors (uwb_ctl, tests) that want every transition, not just
         the latest: same QoS as calibration_status_reader but a deeper history. -->
    <data_reader profile_name="calibration_status_log_reader">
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
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>
    <!-- /uwb/anchors: transient local, keep last 1 -->
    <data_writer profile_name="anchors_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
      <!-- Late joiners (ros2 topic echo with transient local) get the map at the next
           heartbeat: 200 ms instead of Fast DDS's default 3 s. -->
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>200000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <!-- /uwb/anchors: transient local, keep last 1 -->
    <data_reader profile_name="anchors_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>
    <!-- /uwb/anchors/propagated (beside the contract): the map propagated with odometry between
         calibrations; transient local, keep last 1, like /uwb/anchors -->
    <data_writer profile_name="anchors_propagated_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>200000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="anchors_propagated_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>
    <!-- /tf (tf2_msgs/msg/TFMessage): volatile, keep last 100, what tf2 listeners ask for
         (tf2_ros::DynamicListenerQoS: reliable, volatile, depth 100) -->
    <data_writer profile_name="tf_writer">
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
      <!-- Not preallocated: fastddsgen bounds TFMessage at 100 transforms of 255-character frame
           names, and 100 such samples would take 6 MB for messages of a few hundred bytes. -->
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <times>  <!-- NACK suppression 5 ms: see ranges_writer -->
        <nackSupressionDuration>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </nackSupressionDuration>
      </times>
    </data_writer>
    <!-- /tf: volatile, keep last 100 -->
    <data_reader profile_name="tf_reader">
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
    </data_reader>
    <!-- /uwb/anchors/markers (visualization_msgs/msg/MarkerArray for RViz): transient local, keep
         last 1, like /uwb/anchors, so an RViz started later (durability transient local) gets
         the current map's markers -->
    <data_writer profile_name="anchor_markers_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>200000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="anchor_markers_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>
    <!-- each robot's nav_msgs/msg/Odometry (anchors[].odometry_topic): best effort, volatile, so
         ROS 2 default-QoS (reliable) and SensorData (best-effort) publishers both match; every
         sample is summed, so the depth holds a burst -->
    <data_reader profile_name="odometry_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>100</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>
    <!-- /uwb/tags: volatile, keep last 100 -->
    <data_writer profile_name="tags_writer">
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
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
      <times>  <!-- NACK suppression 5 ms: see ranges_writer -->
        <nackSupressionDuration>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </nackSupressionDuration>
      </times>
    </data_writer>
    <!-- /uwb/tags: volatile, keep last 100 -->
    <data_reader profile_name="tags_reader">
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
    </data_reader>
    <!-- /uwb/tags/tag_<hex4>/pose: volatile, keep last 10 -->
    <data_writer profile_name="tag_pose_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>10</depth>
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
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
      <times>  <!-- NACK suppression 5 ms: see ranges_writer -->
        <nackSupressionDuration>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </nackSupressionDuration>
      </times>
    </data_writer>
    <!-- /uwb/tags/tag_<hex4>/pose: volatile, keep last 10 -->
    <data_reader profile_name="tag_pose_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>10</depth>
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
    </data_reader>
    <!-- /diagnostics (diagnostic_msgs/msg/DiagnosticArray, the ROS 2 convention): volatile, keep last 10 -->
    <data_writer profile_name="diagnostics_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>10</depth>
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
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <!-- /diagnostics (diagnostic_msgs/msg/DiagnosticArray, the ROS 2 convention): volatile, keep last 10 -->
    <data_reader profile_name="diagnostics_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>10</depth>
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
    </data_reader>
    <!-- /uwb/localizer/shards (diagnostic_msgs/msg/DiagnosticStatus, beside the contract): each
         localizer shard says every 30 ms that it is there; one not heard from for 0.15 s is
         gone, and the others take its tags (uwb/dds/presence.hpp says why not DDS liveliness).
         Transient local, keep last 1: a shard that starts hears the others' last word at once. -->
    <data_writer profile_name="localizer_shards_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="localizer_shards_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
