<?xml version="1.0" encoding="UTF-8"?>
<!-- holdfast's loopback-only Cyclone DDS configuration (Participant's loopback_only switch, or
     CYCLONEDDS_URI=file://.../cyclone-loopback.xml). No traffic leaves the machine: the only
     interface is lo, multicast is off (so discovery is unicast), and peers are found on
     127.0.0.1 by probing participant indices 0..9 (at most 10 participants per domain and
     machine). On a real network, replace this with your own configuration. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>9</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
