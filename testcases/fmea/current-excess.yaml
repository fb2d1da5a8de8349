extends: _minerva-dp.yaml
id: fmea-current-excess
title: Current of 1.2 m/s, beyond Minerva's capability
fmea: [FMEA-ENV-CURRENT-EXCESS]
tags: [fmea, minerva, environment]
duration: 120 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: current_on
    at: 20 s
    environment:
      current: {model: constant, speed: 1.2, direction: 90}
criteria:
  - name: position error alarm within 30 s
    expect: raised(cs.alarm.position_error, within=30 s, after=current_on)
  - name: thrust finite and saturated, never beyond the bollard limit
    expect: always(abs(thruster.4.thrust) < 360)
    after: current_on
  - name: no thruster declared failed (the shortfall is the current's, not a thruster's)
    expect: always(not (cs.alarm.thruster_failure_1 or cs.alarm.thruster_failure_4 or cs.alarm.thruster_failure_5))
