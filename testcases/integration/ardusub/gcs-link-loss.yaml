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
  - name: the vehicle rises towards the surface
    expect: min(truth.down) < 1 m
    after: link_cut
  - name: the link stays cut
    expect: always(link.disconnected == 1)
    after: link_cut
