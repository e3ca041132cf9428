# Pilot station (package tiltwing_station), node 'station': Foxglove WebSocket bridge and PFD page.
# Validated against tiltwing_station.station_schema.STATION_SCHEMA (units and ranges there).
/**/station:                 # every namespace: a plain "station:" would not reach /NS/station
  ros__parameters:
    ws_host: "127.0.0.1"      # another address exposes the graph and its pilot input to that network
    ws_port: 8765
    http_host: "127.0.0.1"
    http_port: 8080           # the PFD page; 0 = none
    pilot: false              # tiltwing launch --pilot browser sets true: the station is the pilot source
    rate_hz: 50.0             # /pilot/hand rate in pilot mode, Hz (simulation time)
    hand_timeout_s: 0.3       # s of client silence after which the hand is off the stick
    client_rate_max_hz: 250.0 # sustained client messages per channel, Hz
    client_burst: 25
    client_max_bytes: 4096    # B
    pfd_rate_hz: 60.0         # /station/pfd frames, Hz (wall clock)
    discovery_period_s: 0.5   # s
    status_period_s: 1.0      # s
    exclude: ["/parameter_events"]
    speeds_file: ""           # '' = command_filter.yaml of this folder (phase speeds, sec:config)
