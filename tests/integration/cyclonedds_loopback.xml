<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS 0.10 config for the tests: loopback only, no multicast, unicast discovery on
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
    <!-- Small receive buffers (memory flat over hours). Cyclone keeps a received message in
         its receive buffer while it is queued for asynchronous delivery (discovery: every
         peer's SPDP every 30 s), so the buffer's fill pointer creeps forward, each new page
         touched adding to the resident size, until the buffer is full and replaced: with the
         default 1 MiB buffer that took hours, ~8 kB/min of RSS. 32 KiB buffers, each its own
         mapping (the processes set malloc's mmap threshold to 16 KiB,
         legwheel/transport/heap_settings.hpp), are replaced every few minutes and returned to
         the system. 16 KiB chunks: a datagram must fit one, and Cyclone's own (and ROS 2's)
         largest is MaxMessageSize, 14720 B by default. -->
    <Sizing>
      <ReceiveBufferSize>32 KiB</ReceiveBufferSize>
      <ReceiveBufferChunkSize>16 KiB</ReceiveBufferChunkSize>
    </Sizing>
  </Domain>
</CycloneDDS>
