"""ArduSub in the loop: hilbench as ArduPilot's JSON SITL physics and as its DVL.

- `json_codec`: the servo packet ArduPilot sends and the JSON line it reads back.
- `fdm`: the vehicle state in the form that JSON line carries (quaternion, specific force).
- `json_physics`: the lockstep UDP driver (`ArduPilotJsonPhysics`).
- `pwm`: PWM to normalised thruster commands through ArduSub's frame (motor order).
- `mavlink_link`: the operator channel (ground-station heartbeat, modes, arming, SIM_* faults)
  and the `cs.*` signals captured from ArduSub (needs pymavlink, the `ardusub` extra).
- `dvl_mavlink`: hilbench's DVL reading as MAVLink VISION_POSITION_DELTA.
- `dvl_waterlinked`: the same reading as a Water Linked DVL's TCP JSON reports (encoder and a
  strict decoder); `dvl_waterlinked_server`: the unit's TCP server (port 16171), bounded.
- `sitl`: the SITL command line (home altitude 0) and the child process.
- `system`: `ArduSubInTheLoop`, one lockstep exchange per frame over all three channels.
- `control_system`: `ArduSubControlSystem`, the same behind the ControlSystem contract.

Only `mavlink_link` and `dvl_mavlink` need pymavlink; they import it lazily.
"""
