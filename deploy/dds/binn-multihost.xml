<?xml version="1.0" encoding="UTF-8"?>
<!-- OPT-IN: binn across hosts. Fast DDS's builtin transports (UDPv4 on every interface, shared
     memory within a host) and SIMPLE discovery by multicast, with binn's short announcement
     periods. Packets leave this host: use it on a fleet network only, with one domain id per
     fleet (deploy/README.md). Select it with BINN_DDS_PROFILE=deploy/dds/binn-multihost.xml
     (every executable takes its one participant profile, binn.multihost). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="binn.multihost">
      <rtps>
        <useBuiltinTransports>true</useBuiltinTransports>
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
              <count>10</count>
              <period>
                <nanosec>50000000</nanosec>
              </period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
