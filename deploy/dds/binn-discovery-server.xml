<?xml version="1.0" encoding="UTF-8"?>
<!-- binn with a Fast DDS discovery server instead of multicast discovery:
       fastdds discovery -i 0 -l 127.0.0.1 -p 11811      (the server, id 0)
       BINN_DDS_PROFILE=deploy/dds/binn-discovery-server.xml binn-robot ...   (its one participant
       profile, binn.discovery_client, is taken)
     As shipped, the server and its clients are on this host (127.0.0.1); for a fleet, change
     the server address below, add this host's fleet address to the interface whitelist (keep
     127.0.0.1) and set it in the unicast locators (deploy/README.md). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>binn_ds_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <!-- Keep 127.0.0.1 and add the fleet interface's address: Fast DDS reaches the
               participants on its own host (the server, another robot) over loopback, and with
               only the fleet address here they never match (tests/multihost_check.sh). -->
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="binn.discovery_client">
      <rtps>
        <userTransports>
          <transport_id>binn_ds_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <!-- the GUID prefix of `fastdds discovery -i 0` -->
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
            <clientAnnouncementPeriod>
              <nanosec>100000000</nanosec>
            </clientAnnouncementPeriod>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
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
