id: buoyancy-feedforward
title: The known net buoyancy countered from the moment DP engages
category: functional
tags: [minerva, dp, depth, buoyancy]
requires:
  vessel: [minerva-kirkeby-project-corrected]
  because: the 50 N net buoyancy of this Minerva parameter set (A.1.2) sets the 35 N limit
requirements: [REQ-DP-BUOYANCY]
purpose: >
  The Kirkeby project parameter set, corrected, gives Minerva 50 N of net buoyancy
  (appendix A.1.2). The control system is told W and B (ControlConfig's nominal model), so
  it must counter the difference from its first DP period (the restoring-force term g(eta)
  of the DP control law, Fossen 2011 ch. 12) instead of letting the vehicle rise until
  its position and integral actions have built the force up.
vessel: minerva-kirkeby-project-corrected
environment:
  seabed: {depth: 150}
initial: {north: 0, east: 0, depth: 100, heading: 0}
duration: 40 s
seed: 1
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: engaged
    # the first vertical command: the system has engaged (Minerva's vertical thrusters)
    when: abs(cmd.thruster.2) > 0.01 or abs(cmd.thruster.3) > 0.01
    environment: {current: null}  # still water already: the event only marks the time
criteria:
  - name: mean downward thrust over the first 2 s in DP at least 35 N (70 % of the 50 N)
    expect: mean(force.thrust.z) > 35 N
    during: [engaged, engaged + 2 s]
  - name: depth held within 0.5 m
    expect: max(abs(truth.down - cmd.setpoint.depth)) < 0.5 m
