extends: _minerva-dp.yaml
id: fmea-current-excess
title: A current across of about 1.6 times the vessel's top sway speed, beyond its capability
fmea: [FMEA-ENV-CURRENT-EXCESS]
requirements: [REQ-ENV-EXCESS]
tags: [fmea, minerva, environment]
requires:
  sensors: [hipap]  # DP holds position on an absolute position reference (HiPAP or another USBL)
  not_vessel: [bluerov2*]
  because: >-
    on a BlueROV2 (Wu 2018) a current at 100 m of 0.2 m/s or more capsizes the vehicle as
    modelled: the tether's drag and the horizontal thrust act 0.10 m above and 0.085 m below
    its centre of buoyancy against 2.3 N m/rad of righting moment (pitch past 85 deg,
    docs/vehicles.md)
purpose: >
  A 1.2 m/s current across Minerva needs about 840 N of sway force (584 N s^2/m^2 x 1.44
  m^2/s^2) against some 350 N of lateral and toed aft thrust: position is lost whatever the
  design. The DP system must push with what it has, tell the operator (position_error), and
  not blame a thruster for the shortfall.
duration: 150 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: current_on
    at: 60 s
    environment:
      # 1.635 times the strongest current the vessel can hold across (its top sway speed
      # from bollard sway force and damping, docs/vehicles.md): it needs 2.7 times the
      # vessel's sway thrust, beyond capability whatever the design. Minerva: 1.2 m/s
      # (0.734 m/s x 1.635), as the case was written for it; SF 30k: 1.75 m/s.
      current: {model: constant, speed: "${1.635 * vessel.max_speed.sway}", direction: 90}
criteria:
  - name: position error alarm within 30 s
    expect: raised(cs.alarm.position_error, within=30 s, after=current_on)
  - name: the full thrust is used (a horizontal thruster commanded at 90 % or more)
    # the vessel's horizontal thrusters (Minerva: 1, 4, 5)
    expect: max(${vessel.max_abs_cmd.horizontal}) >= 0.9
    after: current_on
    description: "seed margin: a command is at most 1, so no system can be more than 11 % above the 0.9 limit; reaching the bound is the requirement"
  - name: no thruster declared failed (the shortfall is the current's, not a thruster's)
    expect: always(not ${vessel.any_thruster_alarm.horizontal})
