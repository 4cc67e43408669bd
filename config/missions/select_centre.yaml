# Operator-style selection without an operator: point the gimbal, pick the box at the centre of the
# latest received frame (the payload cuts the patch from its own copy of that frame), track, release.
name: select_centre
steps:
  - wait_for_payload: {timeout_s: 30}
  - point_gimbal: {pitch_deg: -60, yaw_deg: 0, duration_s: 2}
  - select: {centre_box: true, w: 40, h: 40, timeout_s: 20}
  - wait_for_state: {state: TRACKING, timeout_s: 20}
  - hold: {duration_s: 10}
  - assert_telemetry: {max_error_px: 50, min_percent: 70}
  - stop_tracking
  - wait_for_state: {state: IDLE, timeout_s: 10}
