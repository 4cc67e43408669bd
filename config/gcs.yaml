# skytrack-gcs: the ground station. Every field is optional; these are the defaults.
# Flags override: --downlink, --uplink, --key, --no-sign, --accept-unsigned, --session-root,
# and for the console --graphics.
identity:
  system_id: 255          # ground station (DESIGN.md)
  component_id: 190       # MAV_COMP_ID_MISSIONPLANNER
  payload_system: 1       # the aircraft
  camera_component: 100   # payload camera with tracking (HEARTBEAT type CAMERA)
  gimbal_component: 154   # gimbal device (HEARTBEAT type GIMBAL)
links:
  downlink: "udpin:0.0.0.0:14550"   # telemetry + sampled frames from the payload (fast, lossy)
  uplink: "udp:127.0.0.1:14555"     # to skytrack-link / the autopilot pass-through; or "serial:/dev/ttyUSB0:57600"
  uplink_bits_per_second: 57600     # the pass-through's rate: our token bucket never sends faster
signing:
  key_file: ""            # from `skytrack-gcs keygen`; relative to this file; empty = unsigned uplink and
                          # nothing received is verified
  sign_uplink: true       # sign the uplink whenever a key is configured
  downlink_require_signed: true  # with a key, what the payload sends (telemetry, frames, acks) is verified:
                          # bad signatures and replays are always refused and counted; true also refuses
                          # unsigned frames (skytrack-payload signs both links once it has the key);
                          # false accepts them, counted and shown as "DOWNLINK UNSIGNED" (a camera that
                          # does not sign)
  state_file: ""          # signing timestamps and replay state across restarts (a restarted ground station
                          # refuses replays of what it received before); "" = <key_file>.gcs-state
commands:
  ack_timeout_ms: 1000    # COMMAND_LONG resent (confirmation + 1) after this without COMMAND_ACK
  default_timeout_s: 10   # a command gives up after this
discovery_interval_ms: 1000   # REQUEST_MESSAGE(CAMERA_INFORMATION) until the payload answers, forever
session:
  root: "sessions"        # a folder per console/run session is made under it (relative to the working dir)
  write_frames: true      # frames/NNNNNNNN.jpg as received
  write_overlays: true    # frames/NNNNNNNN.png with track box, search window and image centre
joystick:
  enabled: true
  device: ""              # substring of the SDL joystick name; empty = the first joystick
  stream_rate_hz: 20      # GIMBAL_MANAGER_SET_MANUAL_CONTROL rate while the stick is off centre
  yaw:   {axis: 0, deadband: 0.05, expo: 0.2, invert: false}
  pitch: {axis: 1, deadband: 0.05, expo: 0.2, invert: true}
  buttons: {0: track, 1: stop, 2: centre, 3: select}
console:
  select_box_px: 48       # initial side of the keyboard selection box, frame pixels
  jog_rate: 0.5           # normalised gimbal rate while an arrow key is held
  jog_hold_ms: 250        # one key press keeps the rate this long (terminal key repeat refreshes it)
  graphics: auto          # the frame: auto = a sixel image where the terminal has sixels (its environment
                          # as libchafa's terminal database reads it: mlterm, foot, WezTerm, ...; else its
                          # answer to Primary Device Attributes: xterm -ti vt340), libchafa symbols otherwise
                          # and always inside tmux/screen; symbols; sixel (forced)
