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
uplink_budget:            # how that rate is divided (gcs/client/.../uplink_budget.hpp); stop tracking and
                          # gimbal pointing/centring always go first
  bits_per_byte: 10       # the pass-through is a UART on the aircraft (start + 8 data + stop bits)
  max_queue_s: 0.5        # our sender never holds more than this much of the rate, and cuts template
                          # chunks so one frame holds the line no longer (88 data bytes at 2400 bit/s)
  shares:                 # guaranteed when every class wants more; each uses what the others leave
    selection: 0.3        # selections and template chunks
    joystick: 0.4         # manual-control setpoints; also caps their rate (2 a second at 2400 bit/s)
    rest: 0.25            # heartbeats, time sync (every 1 s, slower below 9600 bit/s), discovery,
                          # parameters, other commands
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
  stream_rate_hz: 20      # the highest GIMBAL_MANAGER_SET_MANUAL_CONTROL rate (sent when the stick moves);
                          # the joystick's share of the uplink may cap it lower
  keepalive_ms: 300       # an unchanged stick is resent this often: under the payload's
                          # watchdogs.setpoint_timeout_ms (500); at least one setpoint interval of the
                          # joystick's share (refused otherwise: at 2400 bit/s use 600 and a payload
                          # watchdog of 1000)
  min_change: 0.01        # a smaller change of the normalised rates waits for the keepalive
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
video:
  source: auto            # the console's live video: auto = the stream the payload announces
                          # (VIDEO_STREAM_INFORMATION; RTP/UDP is received on listen_address at the announced
                          # port, RTSP is played from the announced URL); off = sampled frames only (a thin
                          # link); udp:PORT = RTP/H.264 on that port; rtsp://HOST:PORT/PATH = that server.
                          # Also `console --video SOURCE`. Whatever the source, the sampled frames are shown
                          # whenever no live picture has arrived for stale_ms.
  listen_address: "0.0.0.0"
  accept_from: ""         # RTP/UDP video only from this address (the payload's); "" = from anyone: RTP is
                          # not authenticated, so anyone who reaches the port could put pictures on screen
  stale_ms: 2000
  max_width_px: 4096      # decoded pictures larger than this are dropped, never shown
  max_height_px: 4096
