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
    <!-- Retransmission tuned for 1 kHz lockstep over a lossy link (measured with
         scripts/net/impair_matrix.py, transport/README.md): a lost sample or estimate is
         noticed at the next heartbeat (at most 1 ms after the write while data is unacked,
         instead of 100 ms) and NACKed at once (NackDelay 0 instead of 100 ms). Idle writers
         still back off to the max interval. -->
    <Internal>
      <HeartbeatInterval min="500 us" minsched="500 us" max="100 ms">1 ms</HeartbeatInterval>
      <NackDelay>0 ms</NackDelay>
    </Internal>
  </Domain>
</CycloneDDS>
