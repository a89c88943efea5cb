<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS on this machine only: the loopback interface, no multicast, discovery by
     unicast to the participants' ports on 127.0.0.1. Use it with
       export CYCLONEDDS_URI=file://$STAR_ROOT/cfg/dds/cyclonedds-localhost.xml
     (docs/ros2.md); the DDS tests run with it, inside a network namespace of their own. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
