<?xml version="1.0" encoding="UTF-8"?>
<!-- greedy-swarm on the namespaced test network of deploy/netns/run-netns-trial.sh. Every
     "host" there is a network namespace whose only link (besides its own lo) is a veth end
     named swarm0 on a private bridge, so one file serves every host: Cyclone binds to the
     interface by name, whatever its address. Discovery (SPDP) by multicast on the bridge,
     data by unicast, as on a robot network (deploy/robot/cyclonedds-robot.xml).
     Outside such a namespace there is no swarm0 and Cyclone refuses to start, which is what
     we want: this file can never put traffic on another interface. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="swarm0" multicast="true"/>
      </Interfaces>
      <AllowMulticast>spdp</AllowMulticast>
      <!-- Below the veth's 1500 B MTU: large samples (LiDAR frames, maps) are split by DDSI
           into fragments that are retransmitted one by one, instead of IP fragments of which
           one lost piece loses the whole datagram. It also makes the bridge's loss rule
           drop whole DDSI messages, one UDP packet each. -->
      <MaxMessageSize>1400B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <!-- One participant per process; the default limit (9) is too low for a swarm. -->
      <MaxAutoParticipantIndex>100</MaxAutoParticipantIndex>
    </Discovery>
    <Internal>
      <!-- Faster loss recovery for reliable topics: a lost packet is noticed at the writer's
           next heartbeat and NACKed after NackDelay (defaults 100 ms each: a lockstep step
           with one lost packet then took about 200 ms instead of about 3 ms). -->
      <HeartbeatInterval min="1 ms" minsched="5 ms">10 ms</HeartbeatInterval>
      <NackDelay>2 ms</NackDelay>
    </Internal>
  </Domain>
</CycloneDDS>
