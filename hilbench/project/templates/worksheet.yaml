# The project's FMEA worksheet: one row per failure mode, cited by the test cases' `fmea:`;
# requirements cited by their `requirements:`. The report lists each with the tests that
# cover it, and the gaps. Layout: hilbench's fixtures/fmea/minerva-dp.yaml.
items:
  - id: FMEA-HIPAP-LOST
    component: HiPAP
    failure_mode: signal lost
    local_effect: no acoustic position fixes
    end_effect: position drifts with the DVL's dead reckoning
    detection: no fix for longer than the alarm delay
    expected_response: alarm; hold position on DVL dead reckoning
    severity: major
requirements:
  - id: REQ-STATION
    text: hold position within 1 m (max) and 0.3 m RMS in calm water
