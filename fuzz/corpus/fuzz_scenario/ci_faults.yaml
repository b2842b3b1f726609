# CI: one fault per repeat on the first 25 m of the Parking Loop (sim/faults.hpp). The expected
# behaviour of each is written beside it and checked by tests/scenarios/closed_loop_scenario_test.cpp.
name: faults
world: ../worlds/parking_loop.yaml
seed: 12
vehicle:
  model: warthog
phases:
  - kind: teach
    pilot:
      speed_mps: 1.0
      distance_m: 25
  # Keep going: the odometry bridges lost scans with its motion prior and the gyro.
  - kind: repeat
    label: radar dropout
    faults:
      radar_drop_probability: 0.2
      radar_outages: [{start_s: 8.0, duration_s: 2.0}]
  # Keep going: a garbled scan fails extraction or ICP and is reported, the estimator continues.
  - kind: repeat
    label: corrupted scans
    faults:
      radar_corrupt_probability: 0.1
  # Keep going: the radar ICP outweighs a biased gyro (0.005 rad/s is 20x the turn-on bias).
  - kind: repeat
    label: gyro bias step
    faults:
      gyro_bias_step: {at_s: 5.0, bias_radps: 0.005}
  # Keep going: 2 s without the gyro; the odometry runs on radar alone.
  - kind: repeat
    label: gyro dropout
    faults:
      gyro_outages: [{start_s: 6.0, duration_s: 2.0}]
  # Keep going: the stack does not use GPS; only the GPS-measured score loses samples.
  - kind: repeat
    label: gps outage
    faults:
      gps_outages: [{start_s: 5.0, duration_s: 10.0}]
  # Keep going: the drive's low-level controller rejects the NaN command and holds the last one.
  - kind: repeat
    label: nan command
    faults:
      nan_commands_at_s: [6.0, 12.0]
  # Halt, intervention: 0.8 m left of the path the corridor (0.5 m) cannot be kept; the pilot
  # drives back onto the route and hands back.
  - kind: repeat
    label: start 0.8 m off
    start_offset: {y_m: 0.8}
  # Keep going: wet, slippery ground (friction 0.2) across the path for 4 m; the MPC sees only the
  # resulting motion.
  - kind: repeat
    label: low friction
    faults:
      friction_patches: [{center: [-8.0, -35.0], radius_m: 2.0, friction: 0.2}]
  # Keep going: a parked car beside the path was moved 1.5 m away after the teach; the scene no
  # longer matches the map there, the rest of the submap still does.
  - kind: repeat
    label: car moved
    faults:
      moved_objects: [{center: [-5.2, -29.6], radius_m: 1.5, shift_m: [0.0, 1.5]}]
recording:
  radar: true
  points: false
