# skytrack-payload — every key with its default. Runs as it is from the repository root:
#   build/bin/skytrack-payload --config config/payload.yaml
# (the simulated camera and gimbal: no hardware, no files). For the aircraft, set camera.uri and
# gimbal.backend; payload-sim.yaml and payload-sim-autonomous.yaml are the short examples.
system_id: 1              # the aircraft's MAVLink system id
camera_component: 100     # we speak as MAV_COMP_ID_CAMERA (HEARTBEAT type CAMERA, with tracking) ...
gimbal_component: 154     # ... and as MAV_COMP_ID_GIMBAL (HEARTBEAT type GIMBAL, the gimbal device)

camera:
  uri: "sim:"             # v4l2:/dev/video0 | file:PATH | images:DIR | sim:CONFIG.yaml | crop:SOURCE
  fov_h_deg: 0            # horizontal field of view; 0 = what the camera says (sim: its config)
  capture_timeout_ms: 1000  # a camera silent this long is reported failed (STATUSTEXT, status)

gimbal:
  backend: sim            # sim | faulhaber-serial | canopen
  role: manager           # manager: we are our own gimbal manager (autopilots that only pass bytes through) |
                          # device: behind ArduPilot (MNT1_TYPE MAVLink gimbal v2) or PX4 (MNT_MODE_OUT 2)
  manager: { system: 0, component: 1 }  # device role: the manager we obey and report to (0 = our system id)
  encoder_rad_per_count: 0.0001   # 100 µrad per count (the paper's controllers)
  # pan:  { min_rad: -3.0, max_rad: 3.0, max_rate_rads: 2.0, max_accel_rads2: 10.0 }
  # tilt: { min_rad: -1.5, max_rad: 0.5, max_rate_rads: 2.0, max_accel_rads2: 10.0 }
  # faulhaber: { device: /dev/ttyS1, baud: 115200, pan: { node: 1 }, tilt: { node: 2 } }
  # canopen:   { interface: can0, pan: { node: 1 }, tilt: { node: 2 } }
  # control:   { GMB_KP: 3.0, GMB_DEADBAND: 1.5 }   # control-law tunables by parameter name

tracker:
  preset: defaults        # defaults (what real footage needs) | paper (the paper exactly)

mode:
  template: ""            # a stored template image for autonomous mode
  autostart: false        # true: search the whole frame for it from the first frame
  generate_template_from_sim: false  # sim camera only: write the template from the sim if missing

links:
  downlink: "udp:127.0.0.1:14550"   # telemetry + sampled frames (where MAVLink ground stations listen)
  uplink: "udpin:0.0.0.0:14555"     # commands, joystick, templates; or serial:/dev/ttyUSB0:57600
  uplink_bps: 57600       # the pass-through's bit rate: answers and status are paced to it

signing:
  required: true          # refuse unsigned, badly signed and replayed uplink frames (counted)
  key_file: "keys/skytrack.key"     # `skytrack-gcs keygen --out keys/skytrack.key`; absent = all refused
                          # with the key, the downlink (telemetry, frames) is signed too (link id 1), and
                          # the ground station refuses what is forged, replayed or, by default, unsigned
  state_file: ""          # signing timestamps across restarts; "" = beside the key file
                          # (the replay state goes beside it: STATE.uplink-streams, STATE.downlink-streams)

telemetry:                # default rates; SET_MESSAGE_INTERVAL changes them at run time
  heartbeat_hz: 1
  attitude_hz: 10         # GIMBAL_DEVICE_ATTITUDE_STATUS
  manager_status_hz: 5    # GIMBAL_MANAGER_STATUS
  tracking_status_hz: 10  # CAMERA_TRACKING_IMAGE_STATUS
  tracker_status_hz: 10   # SKYTRACK_TRACKER_STATUS
  frames_hz: 1            # sampled JPEG frames (SKYTRACK_FRAME_CHUNK)
  frame_jpeg_quality: 60
  frame_max_width: 320

watchdogs:
  gcs_timeout_ms: 3000    # no ground-station heartbeat this long: joystick zeroed, tracking goes on
  setpoint_timeout_ms: 500  # a joystick setpoint older than this means zero rate (the gimbal parameter
                            # GMB_MAN_TOUT, settable in flight, is a second such limit: the shorter wins)

frame_buffer:             # full-resolution frames kept for selections by frame id: by time, within a byte bound
  keep_s: 30              # the frames sent to the ground (the only ones an operator draws on) are kept this long
  recent_s: 1             # every frame is kept this long
  max_mib: 64             # never more than this for all of them (64 MiB: ~70 640x480 BGR frames, on a
                          # PC/104-class computer with 512 MiB); a camera whose one frame exceeds it is refused
  max_target_speed_px_s: 150  # search window growth per second of the selection's age
  min_window_px: 32

stats:
  print_interval_s: 5     # latency and frame-rate counters on stderr; 0 = only at exit

video:                    # live H.264 video (QGroundControl: UDP h.264 on udp_port, or the RTSP URL)
  enabled: false
  transport: udp          # udp: RTP to udp_host:udp_port | rtsp: a server on rtsp_address:rtsp_port/rtsp_path
  udp_host: 127.0.0.1     # the ground station's address
  udp_port: 5600
  rtsp_address: 0.0.0.0
  rtsp_port: 8554
  rtsp_path: /skytrack
  rtsp_max_clients: 4
  width: 0                # 0 = the camera's size; else both, even numbers
  height: 0
  fps: 15                 # frames beyond this rate are skipped
  bitrate_kbps: 1500
  keyframe_interval_s: 1  # how long a viewer that joins late waits for a picture
  burn_in: true           # draw the track box and search window into the picture
