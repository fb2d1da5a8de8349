extends: _minerva.yaml
id: heading-change
title: Heading change 0 to 90 deg and through north, Minerva
tags: [minerva, dp, heading]
requires:
  sensors: [hipap]  # DP holds position on an absolute position reference (HiPAP or another USBL)
  not_vessel: [bluerov2*]
  because: >-
    the reference system's BlueROV2 tuning misses this case's requirement on a BlueROV2 with a
    UGPS (the heading settled in 89 s, not 60 s: REQ-DP-HEADING, docs/vehicles.md): a finding
    about that tuning, for a BlueROV2 version of the case, not a limit to loosen
requirements: [REQ-DP-HEADING, REQ-DP-STATION]
purpose: >
  A 90 deg turn on the spot, then a turn through north (90 -> 330 deg, the short way
  round), to catch heading wrap-around errors at 0/360 deg.
duration: 200 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: turn_east
    at: 10 s
    command: {setpoint: {heading: 90}}
  - name: turn_through_north
    at: 100 s
    command: {setpoint: {heading: 330}}
criteria:
  - name: heading settles within 2 deg after the first turn
    expect: settles(wrap(truth.yaw - cmd.setpoint.heading), 2 deg, within=60 s)
    during: [turn_east, turn_through_north - 0.1 s]
  - name: turn through north takes the short way and settles
    expect: settles(wrap(truth.yaw - cmd.setpoint.heading), 2 deg, within=60 s)
    after: turn_through_north
  - name: the turn through north takes the short way (it passes north; the long way never does)
    expect: eventually(abs(wrap(truth.yaw)) < 5 deg, within=60 s)
    after: turn_through_north
  - name: position held in the 1 m footprint while turning (REQ-DP-STATION)
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: turn_east
