<?xml version="1.0" encoding="UTF-8"?>
<!-- binn's default Fast DDS profile: confined to this host. Shared memory between processes,
     UDP only on 127.0.0.1 (interface whitelist), discovery by unicast to 127.0.0.1 (initial
     peers) with short announcement periods. No packet leaves the host.
     Cross-host use is the explicit opt-in profile binn-multihost.xml (deploy/README.md). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>binn_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>binn_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <!-- initial peers are tried on the ports of participant ids 0..N-1: a world, robots, tools.
             At most 119: a domain's ports are 250 apart, and participant id N's unicast port is
             10 + 2N above its domain's base, so 128 reached the next domain's participants
             (measured: parallel tests on neighbouring domains drove each other's robots).
             A participant beyond the range still sends to every id below it and is found, but
             two beyond it never find each other: with 64 (ids 0-63) a world, 64 robots and the
             launcher's participant left two robots of a k = 64 run unmatched, so 100. -->
        <maxInitialPeersRange>100</maxInitialPeersRange>
        <!-- 4 MiB socket receive buffers (the kernel caps them at net.core.rmem_max): with the
             208 KiB default, a k = 32 lockstep run on two cores dropped 78,000-102,000 datagrams
             (/proc/net/snmp RcvbufErrors: receive threads starved while intents came in bursts),
             each a retransmission a heartbeat later; with 4 MiB, none (docs/performance.md). -->
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="binn.local" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>binn_shm</transport_id>
          <transport_id>binn_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <!-- A participant is dropped when it has not been heard for 2 s; it announces itself
                 every 0.5 s. A robot killed with SIGKILL is noticed by this lease (measured: its
                 state writer's automatic liveliness goes with its participant). binn-world and
                 binn-robot raise it to 2 s + 0.125 s per robot of their run (binn::dds::lease_for):
                 with 2 s, 65 participants (a world and 64 robots) on two cores never finished
                 discovery (docs/performance.md). -->
            <leaseDuration>
              <sec>2</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>500000000</nanosec>
            </leaseAnnouncement>
            <initialAnnouncements>
              <count>10</count>
              <period>
                <nanosec>50000000</nanosec>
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
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>
  </profiles>
</dds>
