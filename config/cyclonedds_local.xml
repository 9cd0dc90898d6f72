<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS 0.10 config for a co-simulation on one machine (evaluate) and the tests: loopback only, no multicast, unicast discovery on
     127.0.0.1 (lo has no MULTICAST flag). Nothing leaves 127.0.0.1. Used via
     CYCLONEDDS_URI=file://<this file>; each test picks its own domain id. -->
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
