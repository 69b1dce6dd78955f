<?xml version="1.0" encoding="UTF-8" ?>
<!-- A loopback-only Fast DDS profile for clients of holdfast's topics written with eProsima
     Fast DDS (FASTRTPS_DEFAULT_PROFILES_FILE=.../fastdds-loopback.xml). Only a UDPv4 transport
     bound to 127.0.0.1 is used: no shared memory (nothing left in /dev/shm when a client is
     killed), no multicast; discovery goes to the initial peer 127.0.0.1, where holdfast's
     loopback Cyclone configuration listens. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>holdfast_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="holdfast_loopback" is_default_profile="true">
      <rtps>
        <name>holdfast_client</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>holdfast_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>
  </profiles>
</dds>
