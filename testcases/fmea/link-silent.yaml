extends: _minerva-dp.yaml
id: fmea-link-silent
title: Control system silent (no telegrams)
fmea: [FMEA-LINK-SILENT]
requirements: [REQ-BENCH-WATCHDOG]
tags: [fmea, minerva, link]
purpose: >
  When the telegrams stop, the vehicle-side watchdog must stop the thrusters instead of
  holding the last command. The watchdog is the bench's (the simulated vehicle's), not the
  control system's, and a silent control system does nothing to judge: both criteria are
  self-checks of the bench, which the other link cases rely on (reported apart).
duration: 120 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: silence
    at: 60 s
    link_fault: {kind: silent}
criteria:
  - name: watchdog within 2 s
    expect: raised(link.watchdog, within=2 s, after=silence)
    kind: bench
  - name: thrusters stopped
    # every thruster of the vessel (was Minerva's 2, 4 and 5 by id)
    expect: always(${vessel.total_abs_thrust.all} < 1)
    after: silence + 5 s
    kind: bench
