extends: _ardusub.yaml
id: ardusub-depth-hold-alt-hold
title: ArduSub holds a commanded depth in ALT_HOLD
tags: [ardusub, sitl, depth]
requirements: [REQ-DP-DEPTH]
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
# Limits from REQ-DP-DEPTH (docs/requirements.md): a change arrives within 0.3 m and never
# overshoots that band; the depth is then held within 0.2 m RMS. Its 90 s are for a 10 m
# change (50 s at 0.2 m/s plus 40 s of ramps); this 5 m change is 25 s plus the same 40 s.
criteria:
  - name: armed in ALT_HOLD before the target
    expect: eventually(cs.mode == 'ALT_HOLD' and cs.signal.armed == 1, within=15 s)
  - name: stays in ALT_HOLD
    expect: always(cs.mode == 'ALT_HOLD')
    after: depth_target
  - name: depth arrives within 0.3 m in 65 s (REQ-DP-DEPTH)
    expect: settles(truth.down - cmd.setpoint.depth, 0.3 m, within=65 s)
    after: depth_target
  - name: no overshoot past the 0.3 m band (REQ-DP-DEPTH)
    expect: max(truth.down - cmd.setpoint.depth) < 0.3 m
    after: depth_target
  - name: depth error RMS once there (REQ-DP-DEPTH)
    expect: rms(truth.down - cmd.setpoint.depth) < 0.2 m
    marginal: 0.1 m
    after: depth_target + 40 s
  - name: ArduSub's depth estimate agrees with the truth
    expect: max(abs(cs.estimate.down - truth.down)) < 0.3 m
    after: depth_target + 40 s
