# Only standard MAVLink (what QGroundControl sends): CAMERA_TRACK_RECTANGLE, then CAMERA_STOP_TRACKING.
name: standard_tracking
steps:
  - wait_for_payload: {timeout_s: 30}
  - start_tracking: {rectangle: [0.45, 0.45, 0.55, 0.55]}
  - wait_for_state: {state: TRACKING, timeout_s: 20}
  - hold: {duration_s: 5}
  - stop_tracking
