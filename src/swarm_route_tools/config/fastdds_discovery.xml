<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS profile for swarm_route runs: a participant announces itself 60 times, every
  100 ms, after it starts (Fast DDS's default is 5 times). A swarm starts many participants
  within a second; with the default, one that missed the first burst is found only at the
  next periodic announcement, about 3 s later (measured: start-up of a 3-robot run 3.7 s
  with the default, 1.2 s with 20 announcements). Forked by the fork server, the 14
  processes of 12 robots start within a second and, on a loaded host, found each other in
  0.8-8 s with 20 announcements (4 of 5 runs over 2 s: announcements missed, then the
  periodic ones), 0.6-0.9 s with 60 (4 runs, load 23-25; docs/performance.md).

  A reliable writer also sends a heartbeat every 100 ms instead of Fast DDS's default 3 s.
  A node flushes its last states before it exits (node_main.flush waits until every reader
  acknowledged them), and a reader acknowledges only on a heartbeat: with the default, that
  wait lasted 0 to 3 s, so each process of a run ended up to 2 s (the flush's bound) late.

  ./swarm-route run and demo use this profile unless FASTRTPS_DEFAULT_PROFILES_FILE is
  already set.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="swarm_route_discovery" is_default_profile="true">
    <rtps>
      <builtin>
        <discovery_config>
          <initialAnnouncements>
            <count>60</count>
            <period><nanosec>100000000</nanosec></period>
          </initialAnnouncements>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>
  <data_writer profile_name="swarm_route_writer" is_default_profile="true">
    <times>
      <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
    </times>
  </data_writer>
</profiles>
