# Base for the FMEA test cases: Minerva holding station at 100 m in a light current, the
# reference DP system on. Not collected itself (its name starts with _). A case that
# `extends:` this lists its own events (lists are replaced, not merged), so it repeats dp_on.
category: failure
tags: [fmea, minerva]
vessel: minerva-kirkeby-master
sensors:
  # The HiPAP's background misbehaviour (wild points, high variance, short freezes: thesis
  # 4.5.2, 5.4) is switched off here so that each case injects exactly one failure mode.
  overrides:
    hipap: {behaviour: []}
environment:
  current: {model: constant, speed: 0.1, direction: 45}
  seabed: {depth: 150}
initial: {north: 0, east: 0, depth: 100, heading: 0}
duration: 150 s
seed: 3
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
