# Base for ArduSub test cases on the standard BlueROV2: six T200s in ArduSub's `vectored`
# frame (FRAME_CONFIG 1; fixtures/vessels/bluerov2.yaml, after Wu 2018), everything else as
# in _ardusub.yaml (the frame follows the vessel). Not collected itself. A case written for
# the Heavy runs on this vehicle by extending it and setting `vessel: bluerov2` (as
# bluerov2-depth-hold-alt-hold.yaml does), or by `extends: _ardusub-bluerov2.yaml`. Mind
# thruster names: the vectored frame's verticals are 5 (right) and 6 (left).
extends: _ardusub.yaml
vessel: bluerov2
