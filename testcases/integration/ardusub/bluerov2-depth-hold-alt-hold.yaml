extends: depth-hold-alt-hold.yaml
id: ardusub-bluerov2-depth-hold-alt-hold
title: ArduSub holds a commanded depth in ALT_HOLD on the standard BlueROV2 (vectored)
vessel: bluerov2
purpose: >
  The same depth hold as ardusub-depth-hold-alt-hold on the six-thruster BlueROV2 (ArduSub's
  default vectored frame, FRAME_CONFIG 1): two vertical T200s (at most 2 x 39.9 N up, 2 x
  51.4 N down) against +4.9 N of net buoyancy, from the surface to 5 m.
