extends: _minerva.yaml
id: lawnmower
title: Lawnmower survey at ${speed} m/s, Minerva (thesis figure 5.1)
tags: [minerva, path]
requires:
  sensors: [hipap]  # DP holds position on an absolute position reference
  vessel: [minerva-*]
  because: >-
    the survey of the thesis's sea trial with Minerva (figure 5.1), at Minerva's survey speeds. On SF 30k the reference system's depth reached 0.22 m at 0.3 m/s (REQ-DP-DEPTH 0.2 m): docs/vehicles.md
requirements: [REQ-PATH-TRACK, REQ-DP-DEPTH]
purpose: >
  The survey pattern of the thesis's sea trial (figure 5.1): parallel legs joined by short
  steps, at about 0.1 m/s as at sea and 0.3 m/s as in the SIL run of section 5.2. The
  cross-track error is measured against the commanded path from the true position.
matrix:
  speed: [0.1, 0.3]
duration: 330 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: survey
    at: 10 s
    command:
      mode: path
      path: {pattern: lawnmower, legs: 3, spacing: 5, length: 20, speed: "${speed}", heading: 0}
criteria:
  - name: cross-track error RMS on the legs
    expect: rms(cmd.path.cross_track) < 0.5 m
    after: survey + 30 s
  - name: cross-track error max
    expect: max(cmd.path.cross_track) < 1.5 m
    after: survey + 30 s
  - name: depth held on the path
    expect: rms(truth.down - 100) < 0.2 m
    after: survey
