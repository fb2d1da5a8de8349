extends: _ardusub.yaml
id: ardusub-thruster-loss
title: A vertical thruster lost - ArduSub keeps its depth on three
tags: [ardusub, sitl, thruster, fmea]
purpose: >
  Vertical thruster 5 (ArduSub's motor 5, front right) stops in hilbench's plant. ArduSub
  does not know; its depth controller must hold depth on the remaining three verticals.
preconditions:
  - an ArduSub SITL build; the vehicle holding 5 m in ALT_HOLD
duration: 100 s
events:
  - name: depth_target
    at: 10 s
    command:
      setpoint: {depth: 5}
  - name: thruster_lost
    at: 50 s
    thruster_failure: {thruster: 5, mode: loss}
criteria:
  - name: the thruster is failed
    expect: always(thruster.5.failed == 1)
    after: thruster_lost
  - name: depth kept within 0.5 m
    expect: max(abs(truth.down - cmd.setpoint.depth)) < 0.5 m
    marginal: 0.3 m
    after: thruster_lost
  - name: depth error RMS after the transient
    expect: rms(truth.down - cmd.setpoint.depth) < 0.15 m
    after: thruster_lost + 15 s
  - name: still armed in ALT_HOLD
    expect: always(cs.mode == 'ALT_HOLD' and cs.signal.armed == 1)
    after: thruster_lost
