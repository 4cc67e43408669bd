# The README's demo: a stored template goes up, the payload locks on, the target drives and turns
# while we hold, and the target must have stayed near the image centre.
name: demo
steps:
  - wait_for_payload: {timeout_s: 30}
  - upload_template: {path: templates/car.pgm, timeout_s: 60}
  - wait_for_state: {state: TRACKING, timeout_s: 30}
  - hold: {duration_s: 20}
  - assert_telemetry: {max_error_px: 40, min_percent: 80}
