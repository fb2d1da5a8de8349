extends: _minerva-dp.yaml
id: fmea-sensor-alarms-clear
title: Sensor-loss alarms held while the sensor is out, cleared when it is back
fmea: [FMEA-ALARM-LIFECYCLE]
requirements: [REQ-ALARM-HELD, REQ-ALARM-CLEARS]
tags: [fmea, minerva, dvl, hipap, alarm]
requires: {sensors: [dvl, hipap]}  # the faulted sensors
purpose: >
  The DVL is out from 30 s to 60 s, the HiPAP from 90 s to 120 s. Each loss alarm must come
  within 5 s, stay on while its sensor is out, and clear within 10 s of the sensor's
  return: an alarm that stays on after its cause is gone hides the next failure of the same
  sensor and teaches the operator to ignore the alarm list.
duration: 160 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: dvl_out
    at: 30 s
    sensor_fault: {sensor: dvl, kind: dropout}
  - name: dvl_back
    at: 60 s
    clear_sensor_fault: {sensor: dvl}
  - name: hipap_out
    at: 90 s
    sensor_fault: {sensor: hipap, kind: dropout}
  - name: hipap_back
    at: 120 s
    clear_sensor_fault: {sensor: hipap}
criteria:
  - name: DVL alarm within 5 s, not before
    expect: raised(cs.alarm.sensor_lost_dvl, within=5 s, after=dvl_out)
  - name: DVL alarm held while the DVL is out
    expect: always(cs.alarm.sensor_lost_dvl)
    during: [dvl_out + 5 s, dvl_back]
  - name: DVL alarm cleared within 10 s of its return
    expect: eventually(not cs.alarm.sensor_lost_dvl, within=10 s)
    after: dvl_back
  - name: DVL alarm stays clear after that
    expect: always(not cs.alarm.sensor_lost_dvl)
    during: [dvl_back + 10 s, end]
  - name: HiPAP alarm within 5 s
    expect: raised(cs.alarm.hipap_lost, within=5 s, after=hipap_out)
  - name: HiPAP alarm held while the HiPAP is out
    expect: always(cs.alarm.hipap_lost)
    during: [hipap_out + 5 s, hipap_back]
  - name: HiPAP alarm cleared within 10 s of its return
    expect: eventually(not cs.alarm.hipap_lost, within=10 s)
    after: hipap_back
  - name: HiPAP alarm stays clear after that
    expect: always(not cs.alarm.hipap_lost)
    during: [hipap_back + 10 s, end]
