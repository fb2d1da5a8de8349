# Base for the ArduSub test cases: your ArduSub SITL build flies a BlueROV2 Heavy (eight
# T200s, ArduSub's vectored_6dof frame) in hilbench's water, with hilbench as its physics,
# its ground station and its DVL (docs/ardusub.md). Not collected itself (its name starts
# with _). Without an ArduSub binary (control.ardupilot.binary, or the environment
# variable HILBENCH_ARDUSUB) every case is SKIPPED with that reason.
#
# The ArduSub frame follows the vessel (frame left out: the one with as many motors as the
# propulsion has thrusters), so a case on the standard BlueROV2 (six T200s, vectored,
# FRAME_CONFIG 1) extends _ardusub-bluerov2.yaml instead, or sets `vessel: bluerov2`.
#
# The vehicle starts at the surface (ArduSub's home altitude is 0) in still water over a
# 20 m seabed, in ALT_HOLD and armed. ArduSub's own sensors (IMU, compass, barometer) are
# simulated by the SITL from the bench's truth; there is no GPS under water, and the DVL
# (VISION_POSITION_DELTA) is the EKF's horizontal velocity source.
category: integration
tags: [ardusub, sitl]
vessel: bluerov2-heavy
sensors: bluerov2
environment:
  seabed: {depth: 20}
initial: {north: 0, east: 0, depth: 0, heading: 0}
seed: 1
log_period: 0.1 s
control:
  ardupilot:
    binary: null              # null: $HILBENCH_ARDUSUB
    # frame: left out, follows the vessel (bluerov2-heavy: vectored_6dof, FRAME_CONFIG 2)
    dvl: {protocol: mavlink}  # VISION_POSITION_DELTA to SERIAL1; waterlinked: TCP JSON on
                              # 127.0.0.1:16171 for a DVL driver such as BlueOS's extension
    sim_rate_hz: 400          # Hz: the control period and the plant step are 2.5 ms
    speedup: 10
    mode: ALT_HOLD
    arm: true
    parameters:
      AHRS_EKF_TYPE: 3        # EKF3, which fuses external navigation
      EK2_ENABLE: 0
      EK3_ENABLE: 1
      VISO_TYPE: 1            # MAVLink: accept VISION_POSITION_DELTA
      VISO_ORIENT: 0          # the bench already rotates the DVL into BODY
      VISO_DELAY_MS: 50       # the bluerov2 suite's DVL latency, 0.05 s
      EK3_SRC1_VELXY: 6       # horizontal velocity from ExternalNav (the DVL)
      EK3_SRC1_POSXY: 0       # no absolute horizontal position: dead reckoning
      EK3_SRC1_POSZ: 1        # depth from the barometer (pressure sensor)
      EK3_SRC1_VELZ: 0
      EK3_SRC1_YAW: 1         # compass
      GPS1_TYPE: 0            # no GPS under water (GPS_TYPE before ArduPilot 4.6)
      SIM_GPS1_ENABLE: 0
      FS_GCS_ENABLE: 4        # ground-station failsafe: SURFACE
      FS_GCS_TIMEOUT: 2       # s without a ground-station heartbeat before it
      FS_PILOT_INPUT: 1       # pilot-input failsafe: warn only (the GCS one acts)
      MAV_GCS_SYSID: 255      # the bench's ground-station system id (SYSID_MYGCS before 4.7)
      BARO_SPEC_GRAV: 1.024   # the SITL's water is 1.024 g/cm3 (AP_Baro_HIL.cpp); at the
                              # default 1.0 ArduSub's depth reads 2.4 % deep
