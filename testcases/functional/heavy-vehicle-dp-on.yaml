id: heavy-vehicle-dp-on
title: DP on with 50 N net buoyancy (Kirkeby project set, corrected)
category: functional
tags: [minerva, dp, depth, buoyancy]
requires:
  vessel: [minerva-kirkeby-project-corrected]
  because: the 50 N net buoyancy of this Minerva parameter set (A.1.2) is the subject
requirements: [REQ-DP-DEPTH-START]
purpose: >
  The Kirkeby project parameter set gives Minerva 50 N of net buoyancy (appendix A.1.2,
  "disputed"). Switched on at rest, the DP system must hold depth from the first second:
  the known net buoyancy is fed forward in heave, so the depth excursion stays small while
  the integral action would still be building up. The start-up is the subject here, so
  the window is the whole run.
vessel: minerva-kirkeby-project-corrected
environment:
  seabed: {depth: 150}
initial: {north: 0, east: 0, depth: 100, heading: 0}
duration: 60 s
seed: 1
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
criteria:
  - name: depth within the 0.3 m depth band from DP on (without the feed-forward about 0.75 m)
    expect: max(abs(truth.down - cmd.setpoint.depth)) < 0.3 m
