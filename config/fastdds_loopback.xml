<?xml version="1.0" encoding="UTF-8"?>
<!--
  Fast DDS participant profile of wing_model: every socket on 127.0.0.1.

  Applied by wing_model.ros_env.ensure_ros_environment whenever ROS_AUTOMATIC_DISCOVERY_RANGE is
  LOCALHOST (or unset) and no Fast DDS profile file is set. rmw_fastrtps's own LOCALHOST mode limits
  discovery to this host but still binds its UDP sockets to 0.0.0.0 and to every interface; this
  profile, loaded with ROS_AUTOMATIC_DISCOVERY_RANGE=SYSTEM_DEFAULT, gives the same localhost-only
  discovery (unicast initial peers on 127.0.0.1, no multicast) with shared memory plus UDP bound to
  the loopback interface only. It interoperates with nodes that use plain LOCALHOST.
  No defaultUnicastLocatorList: with one (127.0.0.1 UDP) every sample went over UDP instead of shared
  memory, and under load a lost datagram of a large chunk waited for the next heartbeat: a run's last
  chunks could miss the recorder when the graph stopped.
  initialAnnouncements: 20 at 0.1 s instead of Fast DDS's 5: with 5, a node that started next to
  running ones waited ~2.4 s (the next 3 s lease announcement) for its first service or topic match
  in most runs; with 20 it matches in 0.1-0.2 s (docs/benchmarks.md, issue 15). Nothing changes once
  the graph runs.
  docs/deployment.md says how to open the graph to other hosts on purpose.
-->
<dds xmlns="http://www.eprosima.com">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>loopback_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
        <maxInitialPeersRange>64</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="wing_model_loopback" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <initialAnnouncements>
              <count>20</count>
              <period><sec>0</sec><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <userTransports>
          <transport_id>shm</transport_id>
          <transport_id>loopback_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
