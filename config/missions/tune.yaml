# Change a tracker parameter (PARAM_SET, confirmed by the PARAM_VALUE echo), then track.
name: tune
steps:
  - wait_for_payload: {timeout_s: 30}
  - set_param: {name: TRK_THRESH, value: 0.9}
  - select: {centre_box: true, w: 32, h: 32}
  - wait_for_state: {state: TRACKING, timeout_s: 20}
  - hold: {duration_s: 5}
  - stop_tracking
