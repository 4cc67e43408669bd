# Manual gimbal: stream joystick-style rates, then come back with an acknowledged angle command.
name: sweep
steps:
  - wait_for_payload: {timeout_s: 30}
  - point_gimbal: {yaw_rate: 0.5, duration_s: 2}
  - point_gimbal: {yaw_rate: -0.5, pitch_rate: 0.2, duration_s: 2}
  - point_gimbal: {pitch_deg: -45, yaw_deg: 0, duration_s: 1}
  - hold: {duration_s: 1}
