extends: _minerva-dp.yaml
id: fmea-control-overrun
title: Control computer overloaded, its period tripled, during a setpoint move
fmea: [FMEA-CS-OVERRUN]
requirements: [REQ-CS-OVERRUN]
tags: [fmea, minerva, link, timing]
requires:
  sensors: [hipap]  # DP holds position on an absolute position reference (HiPAP or another USBL)
  not_vessel: [bluerov2*]
  because: >-
    the reference system's BlueROV2 tuning misses this case's requirement on a BlueROV2 with a
    UGPS (the new position was reached in 120 s, not 40 s, docs/vehicles.md): a finding about
    that tuning, for a BlueROV2 version of the case, not a limit to loosen
purpose: >
  The control computer overruns: from 50 s on (DP settled) its control period is 0.3 s instead of the
  nominal 0.1 s (the bench steps it only every third period; the thrusters hold its last
  telegram between). A control system that integrates over the period it measures keeps its
  response; one that assumes the nominal period runs its reference model, integral and
  monitoring at a third of their speed. A 5 m move north and a 45 deg turn follow under the overrun.
duration: 180 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: overrun
    at: 50 s
    link_fault: {kind: overrun, params: {extra: 0.2 s}}
  - name: move
    at: 60 s
    command: {setpoint: {north: 5, heading: 45}}
criteria:
  - name: reaches the new position within 0.3 m in 40 s and stays
    expect: settles(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east), 0.3 m, within=40 s)
    after: move
  - name: reaches the new heading within 2 deg in 40 s and stays
    expect: settles(wrap(truth.heading - cmd.setpoint.heading), 2 deg, within=40 s)
    after: move
  - name: no false thruster-failure alarm
    expect: always(not ${vessel.any_thruster_alarm.all})
