<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS on 127.0.0.1 only. Where the loopback also carries the rig's addresses (the HIL tests put
     192.168.1.x on it so the replay sends from the lidars' addresses), Fast DDS 2.9's built-in transport
     does not meet Cyclone (measured: no sample in 20 s); pinned to 127.0.0.1 it does at once. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>udp_lo</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="lo_only" is_default_profile="true">
    <rtps>
      <userTransports><transport_id>udp_lo</transport_id></userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
