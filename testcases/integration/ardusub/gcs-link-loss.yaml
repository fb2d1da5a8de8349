extends: _ardusub.yaml
id: ardusub-gcs-link-loss
title: Ground-station link lost - ArduSub surfaces
tags: [ardusub, sitl, link, failsafe]
purpose: >
  When the ground station's heartbeats and MANUAL_CONTROL stop, ArduSub's GCS failsafe
  (FS_GCS_ENABLE 4, FS_GCS_TIMEOUT 2 s) switches to SURFACE and the vehicle rises. The DVL
  link is its own connection and stays up.
preconditions:
  - an ArduSub SITL build; the vehicle holding 5 m in ALT_HOLD
duration: 90 s
events:
  - name: depth_target
    at: 10 s
    command:
      setpoint: {depth: 5}
  - name: link_cut
    at: 40.5 s
    link_fault: {kind: disconnect}
criteria:
  - name: no SURFACE while the link is up
    expect: always(cs.mode != 'SURFACE')
    during: [depth_target, link_cut]
  - name: SURFACE within 5 s of the cut
    expect: eventually(cs.mode == 'SURFACE', within=5 s)
    after: link_cut
  # "rises" needs the vehicle deep first: a vehicle that never left the surface passed
  # `min(truth.down) < 1 m`. 25 s: the 2 s of FS_GCS_TIMEOUT and 4 m at 0.2 m/s, the working
  # vertical speed of REQ-DP-DEPTH.
  - name: at the 5 m target before the cut
    expect: max(abs(truth.down - cmd.setpoint.depth)) < 0.5 m
    during: [depth_target + 20 s, link_cut]
  - name: the vehicle rises from 5 m to within 1 m of the surface in 25 s
    expect: eventually(truth.down < 1 m, within=25 s)
    after: link_cut
  - name: the link stays cut
    expect: always(link.disconnected == 1)
    after: link_cut
