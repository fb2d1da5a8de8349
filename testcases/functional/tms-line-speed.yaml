extends: _minerva.yaml
id: tms-line-speed
title: Survey line at 0.8 m/s on a short tether (from a TMS), Minerva
tags: [minerva, path, speed]
requires:
  sensors: [hipap]  # DP holds position on an absolute position reference
  vessel: [minerva-*]
  because: >-
    0.8 m/s is where Minerva's quadratic damping dominates, and the plan's schedule is Minerva's. On SF 30k the reference system's depth reached 1.45 m on the line (0.3 m): docs/vehicles.md
requirements: [REQ-PATH-TRACK, REQ-PATH-SPEED]
purpose: >
  Deployed from a tether management system, the vehicle pulls a short, thin tether whose
  drag is small beside its own: modelled here as no umbilical at all. A 200 m survey line
  is run at 0.8 m/s, where the hull's quadratic damping dominates. A sonar survey needs the
  planned speed (ping density along the line) and schedule: the control system must feed
  the damping of the commanded velocity forward, not leave it to the integral to find.
  The plan, starting at 0.1 m/s^2 from rest: 68.8 m along the line 90 s after its start.
vessel: {overrides: {umbilical: null}}
duration: 130 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: line
    at: 10 s
    command: {waypoints: {points: [[0, 0, 100], [0, 200, 100]], speed: 0.8}}
criteria:
  - name: speed along the line (over ground, east) within 7 % of the commanded 0.8 m/s
    expect: (final(truth.east) - min(truth.east)) / 60 s > 0.744 m/s
    during: [line + 40 s, line + 100 s]
    description: >-
      The distance made good along the line (it runs east) over 60 s at cruise, so a vehicle
      that crabs is judged on its speed along the line, not its body's surge. Seed margin: the
      requirement is a tolerance of 7 % below the commanded speed, so a system running at
      exactly 0.8 m/s has 7.5 % to spare; no system can have 20 %.
  - name: on schedule, no more than 5 m behind the plan (68.8 m) 90 s into the line
    expect: final(truth.east) - 68.8 m > -5 m
    during: [line, line + 90 s]
  - name: cross-track error below 1.5 m (REQ-PATH-TRACK)
    expect: max(abs(cmd.path.cross_track)) < 1.5 m
    after: line + 10 s
  - name: depth held on the line
    expect: max(abs(truth.down - 100 m)) < 0.3 m
    after: line
