extends: _minerva-dp.yaml
id: fmea-link-silent
title: Control system silent (no telegrams)
fmea: [FMEA-LINK-SILENT]
tags: [fmea, minerva, link]
purpose: >
  When the telegrams stop, the vehicle-side watchdog must stop the thrusters instead of
  holding the last command.
duration: 90 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: silence
    at: 30 s
    link_fault: {kind: silent}
criteria:
  - name: watchdog within 2 s
    expect: raised(link.watchdog, within=2 s, after=silence)
  - name: thrusters stopped
    expect: always(abs(thruster.4.thrust) + abs(thruster.5.thrust) + abs(thruster.2.thrust) < 1)
    after: silence + 5 s
