<?xml version="1.0" encoding="UTF-8"?>
<!--
  v2vlp QoS profiles (Fast DDS 2.9 XML). The v2vlp commands load this file by default; replace it
  with FASTRTPS_DEFAULT_PROFILES_FILE=FILE or with the commands' profiles option. The participants
  library looks every DataWriter/DataReader QoS up here by profile name: a replacement file must
  define the same data_writer/data_reader profile names.

  Rates: a beacon every 0.1 s (the highest CAM rate, 10 Hz), photodiode samples at tens of Hz.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- UDPv4 within and between hosts; shared memory as an option for one host (see below). -->
      <transport_descriptor>
        <transport_id>v2vlp_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>v2vlp_udpv4</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>

    <!--
      Small deployments: simple (multicast) discovery, UDPv4 only (loopback within a host).
      Not shared memory by default: with Fast DDS 2.9 a process that is killed (SIGKILL, a crash)
      leaves its shared-memory port behind, and the restarted process that takes the same
      participant id may receive nothing for seconds (Fast DDS PR #4728, not in 2.9.1). A
      localizer must come back within a second after a crash, so the default trades the shared
      memory's lower latency for that.
    -->
    <participant profile_name="v2vlp_participant" is_default_profile="true">
      <rtps>
        <name>v2vlp</name>
        <userTransports>
          <transport_id>v2vlp_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- Shared memory + UDPv4, for processes of one host that are not expected to crash. -->
    <participant profile_name="v2vlp_participant_shm">
      <rtps>
        <name>v2vlp</name>
        <userTransports>
          <transport_id>v2vlp_shm</transport_id>
          <transport_id>v2vlp_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!--
      DDS-Security: the default participant (UDPv4) with Fast DDS's builtin plugins switched on:
      authentication (PKI-DH), access control (Access-Permissions) and encryption (AES-GCM-GMAC).
      The six files are each participant's own, so they are not here: the v2vlp commands add them
      from their security directory and identity options (DIR as scripts/make_security.sh writes
      it, NAME one of its participants; with those options this is their default participant
      profile), an application with v2vlp::participants::SecurityFiles (security.hpp) or the
      OwnedParticipant that takes one. Used without files, the OwnedParticipant refuses this
      profile with a message saying so. To use it
      without that API, copy it under another name and add the six properties (DIR an absolute
      path, so file:///...), each as <property><name>N</name><value>V</value></property>:
          dds.sec.auth.builtin.PKI-DH.identity_ca                file://DIR/ca_cert.pem
          dds.sec.auth.builtin.PKI-DH.identity_certificate       file://DIR/NAME/cert.pem
          dds.sec.auth.builtin.PKI-DH.private_key                file://DIR/NAME/key.pem
          dds.sec.access.builtin.Access-Permissions.permissions_ca  file://DIR/ca_cert.pem
          dds.sec.access.builtin.Access-Permissions.governance      file://DIR/governance.smime
          dds.sec.access.builtin.Access-Permissions.permissions     file://DIR/NAME/permissions.smime
      What is protected is the signed governance's to say (make_security.sh: no unauthenticated
      participants; discovery, liveliness, RTPS messages and the v2vlp/* topics encrypted).
    -->
    <participant profile_name="v2vlp_participant_secure">
      <rtps>
        <name>v2vlp</name>
        <propertiesPolicy>
          <properties>
            <property><name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value></property>
            <property><name>dds.sec.access.plugin</name><value>builtin.Access-Permissions</value></property>
            <property><name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC</value></property>
          </properties>
        </propertiesPolicy>
        <userTransports>
          <transport_id>v2vlp_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!--
      Large deployments (many vehicles, e.g. a SUMO scenario): discovery through a Discovery Server
      instead of multicast, so that discovery traffic grows with the number of participants, not
      with its square. Start the server first:
          fastdds discovery -i 0 -l 127.0.0.1 -p 11811
      (server id 0 has the GUID prefix below; on several hosts use the server host's address in
      the locator below and in -l).
    -->
    <participant profile_name="v2vlp_participant_discovery_client">
      <rtps>
        <name>v2vlp</name>
        <userTransports>
          <transport_id>v2vlp_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>127.0.0.1</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!--
      Beacons: the latest state is what counts, a lost one is replaced 0.1 s later, so BEST_EFFORT
      and KEEP_LAST small. Deadline 0.25 s = 2.5 beacon periods (two beacons missed in a row);
      lifespan 0.5 s = 5 periods: an older beacon is useless for the localizer's frame matching.
      Lifespan compares the DDS source timestamp with the reader's clock: hosts need synchronised
      clocks (GNSS time on vehicles).
    -->
    <data_writer profile_name="v2vlp_beacon_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances></resourceLimitsQos>  <!-- keyed topics: one instance per station/link, hundreds with the SUMO bridge; 0 = unlimited (Fast DDS default: 10 instances) -->
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>250000000</nanosec></period></deadline>
        <lifespan><duration><sec>0</sec><nanosec>500000000</nanosec></duration></lifespan>
      </qos>
    </data_writer>
    <!-- Requested deadline 1 s (10 periods): compatible with the writer's 0.25 s; a reader that
         needs a tighter one asks for it. Depth 4 per station absorbs a burst between two takes. -->
    <data_reader profile_name="v2vlp_beacon_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>4</depth>
        </historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>1</sec><nanosec>0</nanosec></period></deadline>
      </qos>
    </data_reader>

    <!-- Photodiode samples: a stream; a lost sample only thins the stream, so BEST_EFFORT. -->
    <data_writer profile_name="v2vlp_photodiode_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>8</depth>
        </historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="v2vlp_photodiode_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>64</depth>
        </historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <!-- Relative poses: the product; RELIABLE, and TRANSIENT_LOCAL with a short history so that a
         late-joining consumer (display, recorder) gets the latest poses at once. -->
    <data_writer profile_name="v2vlp_relative_pose_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>20</depth>
        </historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances></resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="v2vlp_relative_pose_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>100</depth>
        </historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- Absolute poses from fixed lights: the same contract as the relative poses. -->
    <data_writer profile_name="v2vlp_absolute_pose_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>20</depth>
        </historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances></resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="v2vlp_absolute_pose_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>100</depth>
        </historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- Ground truth (simulation only): the latest position per station. -->
    <data_writer profile_name="v2vlp_ground_truth_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="v2vlp_ground_truth_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>8</depth>
        </historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <!-- Who each station is (SUMO id, type): one sample per vehicle, kept for late joiners. -->
    <data_writer profile_name="v2vlp_station_info_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances></resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="v2vlp_station_info_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
