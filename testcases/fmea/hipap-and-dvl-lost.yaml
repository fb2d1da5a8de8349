extends: _minerva-dp.yaml
id: fmea-hipap-and-dvl-lost
title: HiPAP and DVL lost together for 60 s
fmea: [FMEA-POSREF-AND-DVL-LOST]
requirements: [REQ-MODE-DEGRADED, REQ-ALARM-CLEARS]
tags: [fmea, minerva, hipap, dvl, position_reference, mode]
requires:
  sensors: [dvl, hipap]  # the faulted sensors
  dvl_bottom_lock: true  # the DVL's bottom track is what the fault takes away
purpose: >
  A common cause (the vehicle's acoustic and Doppler sensors share a power supply) takes
  the HiPAP and the DVL out together: no position reference and no velocity aiding. The
  system must raise both alarms, stop reporting full DP (its mode is a degraded one while
  it dead reckons on its model alone), keep the drift no faster than the 0.1 m/s current,
  and return to full DP once both are back.
duration: 160 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: hipap_out
    at: 30 s
    sensor_fault: {sensor: hipap, kind: dropout}
  - name: dvl_out
    at: 30 s
    sensor_fault: {sensor: dvl, kind: dropout}
  - name: dvl_back
    at: 90 s
    clear_sensor_fault: {sensor: dvl}
  - name: hipap_back
    at: 90 s
    clear_sensor_fault: {sensor: hipap}
criteria:
  - name: HiPAP alarm within 5 s, not before
    expect: raised(cs.alarm.hipap_lost, within=5 s, after=hipap_out)
  - name: DVL alarm within 5 s, not before
    expect: raised(cs.alarm.sensor_lost_dvl, within=5 s, after=dvl_out)
  - name: no claim of full DP while blind
    expect: always(cs.mode != 'dp')
    during: [hipap_out + 5 s, hipap_back]
  - name: drift no faster than the current (6 m in 60 s)
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 6 m
    during: [hipap_out, hipap_back]
  - name: full DP again within 30 s of the return
    expect: eventually(cs.mode == 'dp', within=30 s)
    after: hipap_back
