extends: _ardusub.yaml
id: ardusub-depth-hold-alt-hold
title: ArduSub holds a commanded depth in ALT_HOLD
tags: [ardusub, sitl, depth]
purpose: >
  ArduSub's depth controller, on the depth it reads from its simulated pressure sensor,
  takes the BlueROV2 Heavy from the surface to a 5 m depth target and holds it there.
preconditions:
  - an ArduSub SITL build (HILBENCH_ARDUSUB or control.ardupilot.binary)
  - still water; the vehicle at the surface, ALT_HOLD, armed
duration: 90 s
events:
  - name: depth_target
    at: 15 s
    command:
      setpoint: {depth: 5}
criteria:
  - name: armed in ALT_HOLD before the target
    expect: eventually(cs.mode == 'ALT_HOLD' and cs.signal.armed == 1, within=15 s)
  - name: stays in ALT_HOLD
    expect: always(cs.mode == 'ALT_HOLD')
    after: depth_target
  - name: depth settles within 0.2 m in 40 s
    expect: settles(truth.down - cmd.setpoint.depth, 0.2 m, within=40 s)
    after: depth_target
  - name: depth error RMS once settled
    expect: rms(truth.down - cmd.setpoint.depth) < 0.1 m
    marginal: 0.05 m
    after: depth_target + 40 s
  - name: ArduSub's depth estimate agrees with the truth
    expect: max(abs(cs.estimate.down - truth.down)) < 0.3 m
    after: depth_target + 40 s
