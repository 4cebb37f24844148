<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Cyclone DDS 0.10 configuration of the interop SCAS (cyclone-scas): loopback only.
  * UDP on 127.0.0.1 only, no multicast at all (SPDP included): AllowMulticast false.
  * Unicast discovery: peer 127.0.0.1 without a port, which Cyclone expands to the well-known
    unicast discovery ports of participant indices 0..MaxAutoParticipantIndex (31, as the Fast
    DDS loopback profile's maxInitialPeersRange 32 of deploy/dds/profiles.xml), so it finds the
    Fast DDS nodes (whose ids start at 0) and they find it (ParticipantIndex auto: the first free
    index, probed by binding its port).
  * Participant lease 2 s, as the Fast DDS nodes' (docs/icd.md "Transport and discovery").
  Use: CYCLONEDDS_URI=file://$PWD/cyclonedds-loopback.xml or cyclone-scas --config FILE.
  Domain ids: the standard port mapping (7400 + 250 d + 10 + 2 i) fits 16 bits with i <= 31
  only for d <= 232 (as rig-plant's domain option range).
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>31</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
      <LeaseDuration>2s</LeaseDuration>
    </Discovery>
  </Domain>
</CycloneDDS>
