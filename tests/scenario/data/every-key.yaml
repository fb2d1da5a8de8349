# Every key of the language once, so that the loader and the JSON Schema are held to agree.
id: every-key
title: Every key
category: integration
tags: [smoke]
requirements: [REQ-1]
fmea: [FMEA-1]
purpose: exercise the schema
preconditions: [none]
vessel: {fixture: minerva-kirkeby-master, overrides: {W: 1000}}
sensors: {fixture: minerva, overrides: {hipap: {rate: 1.0}}}
uncertainty: {enabled: true, spread: [0.8, 1.2], terms: [added_mass, mass], seed_offset: 3}
environment:
  current: {model: gauss_markov, speed: 0.2, mu: 0.01, sigma: 0.005, min_speed: 0.0,
            max_speed: 0.5, direction: 30, direction_sigma: 0.1}
  waves: {model: jonswap, hs: 1.5, tp: 8, gamma: 3.3, direction: 200, components: 50}
  seabed: {depth: 400, slope: 2, slope_direction: 90}
  ship: {north: 10, east: -5, heading: 15, speed: 0.5, path: [[0, 0], [100, 0]]}
link: {kind: tcp, pacing: realtime, options: {port: 5000}}
control: {module: "my_dp.controller:DP", parameters: {gain: 2}}
initial: {north: 1, east: 2, depth: 50, heading: 10, roll: 0, pitch: 0, u: 0.1, v: 0, w: 0,
          p: 0, q: 0, r: 1}
duration: 10 min
seed: 7
step: 0.01
control_period: 0.1
log_period: 0.1
events:
  - {name: go, at: 0, command: {mode: dp, setpoint: {north: 0, east: 0, depth: 50, heading: 0}}}
  - {at: 10, command: {waypoints: {points: [[0, 0, 50], [10, 0, 50]], speed: 0.3}}}
  - {at: 20, command: {mode: path, path: {pattern: lawnmower, legs: 4, spacing: 5, length: 30,
                                         speed: 0.4, heading: 45, turn: left, depth: 60}}}
  - {at: 30, environment: {current: {model: constant, speed: 0.5, direction: 90}, waves: null}}
  - {name: hipap_bias, at: 40, sensor_fault: {sensor: hipap, kind: bias, field: north, value: 2,
                                            duration: 20 s}}
  - {at: 45, sensor_fault: {sensor: dvl, kind: dropout, mean_interval: 30, episode: 2}}
  - {at: 50, clear_sensor_fault: {sensor: dvl, kind: dropout}}
  - {name: loss, at: 60, thruster_failure: {thruster: "1", mode: stuck,
                                            params: {speed_fraction: 0.3}}}
  - {at: 90, restore_thruster: {thruster: "1"}}
  - {at: 100, link_fault: {kind: jitter, params: {std: 50 ms}}}
  - {at: 110, clear_link_fault: {}}
  - {name: trip, when: "power.total > 10 kW", delay: 1 s, edge: rising, once: true, power: trip}
  - {when: power.tripped < 0.5, edge: falling, once: false, power: restore}
  - {at: 590, end: time is up}
criteria:
  - name: bias alarm
    expect: raised(cs.alarm.hipap_jump, within=5 s, after=hipap_bias)
    marginal: 2 s
    description: the observer flags the jump
  - name: position
    expect: rms(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 30 cm
    marginal: 20
    unit: cm
    during: [go + 60 s, "end - 10 s"]
  - name: back in place
    expect: eventually(hypot(truth.north, truth.east) < 1 m, within=60 s)
    after: loss
  - name: quiet
    expect: always(not cs.alarm.power) or holds_for(power.tripped > 0.5, 10 s)
    after: start
    until: loss
