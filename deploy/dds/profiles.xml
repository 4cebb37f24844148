<?xml version="1.0" encoding="UTF-8" ?>
<!--
  ClearRig DDS profiles (Fast DDS 2.9 XML).

  clearrig_loopback  (the default participant profile; used by every ClearRig program and test)
      Keeps all traffic on this host: transports are shared memory and UDPv4 bound to 127.0.0.1
      only (no built-in transports, no multicast). Discovery is unicast to 127.0.0.1: the
      metatraffic unicast locator is 127.0.0.1 and the initial peers are 127.0.0.1 with the
      well-known ports of participant ids 0..31 (port-less locator expanded by
      maxInitialPeersRange), so many processes on one host find each other.
      Participant lease 2 s, announced every 0.5 s: a silent peer is dropped within 2 s.

  clearrig_lab       (documented for a real lab network; never used by tests)
      SHM + UDPv4 on all interfaces with the standard SPDP multicast discovery (the default SPDP multicast group),
      lease 3 s. Select it with the option dds-profile-name=clearrig_lab or by setting
      is_default_profile below. Use it only on an isolated rig network.

  Topic QoS: one data_writer / data_reader profile per topic, named after the topic
  ("clearrig/sensors", ...). See docs/icd.md.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>clearrig_shm</transport_id>
        <type>SHM</type>
        <segment_size>2097152</segment_size>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>clearrig_udp_loopback</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>clearrig_udp_lab</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="clearrig_loopback" is_default_profile="true">
      <rtps>
        <name>clearrig</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>clearrig_shm</transport_id>
          <transport_id>clearrig_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>2</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>500000000</nanosec>
            </leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period>
                <sec>0</sec>
                <nanosec>100000000</nanosec>
              </period>
            </initialAnnouncements>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="clearrig_lab">
      <rtps>
        <name>clearrig_lab</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>clearrig_shm</transport_id>
          <transport_id>clearrig_udp_lab</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>3</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
          <!-- No metatraffic locator lists: Fast DDS then announces on its default SPDP
               multicast group and the default unicast ports of every interface. -->
        </builtin>
      </rtps>
    </participant>

    <!-- Topic QoS. Frames: reliable, volatile, keep-last 4096: a recording driver may lag up to
         4096 frames without loss, and a writer never blocks on a slow or dead reader.
         Data-sharing is OFF on the frame topics: frames go over the SHM transport. Fast DDS 2.9
         data-sharing sends one ACKNACK per sample taken (through the transport, waking the
         writer's receive thread); for one small frame per step that costs more CPU and latency
         than the SHM copy (bench_rig, docs/benchmarks.md "Rig (bench_rig, issue 9)"). -->
    <data_writer profile_name="clearrig/sensors">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos><resourceLimitsQos><max_samples>4096</max_samples><max_instances>1</max_instances><max_samples_per_instance>4096</max_samples_per_instance><allocated_samples>256</allocated_samples></resourceLimitsQos></topic>
    </data_writer>
    <data_reader profile_name="clearrig/sensors">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos><resourceLimitsQos><max_samples>4096</max_samples><max_instances>1</max_instances><max_samples_per_instance>4096</max_samples_per_instance><allocated_samples>256</allocated_samples></resourceLimitsQos></topic>
    </data_reader>

    <data_writer profile_name="clearrig/actuators">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>100000000</nanosec></announcement_period>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos><resourceLimitsQos><max_samples>4096</max_samples><max_instances>1</max_instances><max_samples_per_instance>4096</max_samples_per_instance><allocated_samples>256</allocated_samples></resourceLimitsQos></topic>
    </data_writer>
    <data_reader profile_name="clearrig/actuators">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos><resourceLimitsQos><max_samples>4096</max_samples><max_instances>1</max_instances><max_samples_per_instance>4096</max_samples_per_instance><allocated_samples>256</allocated_samples></resourceLimitsQos></topic>
    </data_reader>

    <data_writer profile_name="clearrig/pilot">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos><resourceLimitsQos><max_samples>4096</max_samples><max_instances>1</max_instances><max_samples_per_instance>4096</max_samples_per_instance><allocated_samples>256</allocated_samples></resourceLimitsQos></topic>
    </data_writer>
    <data_reader profile_name="clearrig/pilot">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos><resourceLimitsQos><max_samples>4096</max_samples><max_instances>1</max_instances><max_samples_per_instance>4096</max_samples_per_instance><allocated_samples>256</allocated_samples></resourceLimitsQos></topic>
    </data_reader>

    <!-- Trace blocks (plant -> driver): 32 sensor + 32 actuator frames + 32 pilot commands each,
         ~17 kB. Lossless: keep-all, at most 256 blocks (8192 frames, 4.4 MB) in the writer's
         history and as many in the reader's. A block the driver has not acknowledged is never
         replaced: when the history is full, write() returns at once (max_blocking_time 0) and
         the plant decides (lockstep: waits for room, bounded; real time: rig fault). A full
         reader rejects blocks until the driver takes some; the writer's 20 ms heartbeat makes
         the reader ask for them again soon (default 3 s). docs/icd.md "Trace delivery". -->
    <data_writer profile_name="clearrig/trace">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>0</sec><nanosec>0</nanosec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos><resourceLimitsQos><max_samples>256</max_samples><max_instances>1</max_instances><max_samples_per_instance>256</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos></topic>
    </data_writer>
    <data_reader profile_name="clearrig/trace">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos><resourceLimitsQos><max_samples>256</max_samples><max_instances>1</max_instances><max_samples_per_instance>256</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos></topic>
    </data_reader>

    <!-- Config, control, status, progress: data-sharing left at its default (AUTO) between
         the nodes. The driver (RigClient) turns shared memory and data-sharing off for its own
         participant, whatever this file says, and announces a 5 s lease (docs/icd.md "The
         driver's link"): the long-lived driver cached a node's shared-memory port by number,
         a restarted node reuses the number with a new segment, and the driver then wrote into
         the dead segment or stayed deaf for the rest of its life.
         Heartbeats every 100 ms on config, control and status: a sample lost while its reader
         was stopped (SIGSTOP, a loaded host) is sent again within 100 ms, and the later ones a
         reliable reader holds behind it are released (the default period is 3 s, longer than
         the driver's 2 s silence bound). -->
    <!-- Configuration: the last one is kept for late joiners (a restarted node gets it). -->
    <data_writer profile_name="clearrig/config">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="clearrig/config">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>

    <!-- Run control: volatile, so a restarted node never replays an old START. -->
    <data_writer profile_name="clearrig/control">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="clearrig/control">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
    </data_reader>

    <!-- Status: keyed by node_id, last sample per node kept for late joiners. -->
    <data_writer profile_name="clearrig/status">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="clearrig/status">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>

    <data_writer profile_name="clearrig/progress">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="clearrig/progress">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>
  </profiles>
</dds>
