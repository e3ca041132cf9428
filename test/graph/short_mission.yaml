# A short scripted flight for the graph tests: lift-off, hover climb, forward acceleration
# with a lateral input, about 20 s of simulated time.
name: short_graph_mission
default_timeout_s: 60
on_timeout: abort
segments:
  - name: ground
    hand: {x: 0.0, y: 0.0, z: 0.0}
    duration_s: 1.0
  - name: climb
    hand: {x: 0.0, y: 0.0, z: 0.0}
    heave: 1
    until: "h > 10 m"
  - name: accelerate_and_sidestep
    hand: {x: 0.6, y: 0.3, z: 0.0}
    heave: 1
    duration_s: 6.0
  - name: hold
    hand: {x: 0.0, y: 0.0, z: 0.0}
    heave: 0
    duration_s: 60.0
