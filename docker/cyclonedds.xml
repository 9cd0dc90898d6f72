<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS 0.10 config for the two containers of compose.yaml. Multicast on Docker bridge
     networks is unreliable, so discovery is unicast to the two service host names, listed in
     BOTH containers (a peer that does not resolve at start-up is logged once and never retried:
     listing both ways means whichever starts second still finds the first). Host names must
     not contain '_': Cyclone 0.10 rejects them ("add_peer_addresses: sim_server: unknown
     address" even though the name resolves), hence the service name sim-server. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="sim-server"/>
        <Peer address="estimator"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
