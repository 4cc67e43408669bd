# The simulated world (payload/sim). This file IS the embedded default: `sim:` with no file gives
# exactly these values (a unit test checks it), so copy it to start your own world. Every field is
# optional; left out it keeps the value shown. Unknown keys are refused by name.
#
# World frame, metres: flat ground, x to the right of the ground map (east), y down the map (south);
# the map's centre is (0, 0). Headings: 0 = +x, positive toward +y (clockwise seen from above).
# Camera: ideal pinhole on a pan/tilt gimbal; pan = tilt = 0 looks straight down (nadir), pan > 0
# swings the view right, tilt > 0 up (as skytrack::gimbal). Relative image paths are resolved
# against this file's folder.

seed: 1                      # every random choice (procedural map, noise, drops, bursts, cloud) derives from it

camera:
  width_px: 640
  height_px: 480
  hfov_deg: 30.0             # horizontal field of view; pixels are square
  fps: 30.0                  # frame n shows the world at time n / fps

aircraft:
  altitude_m: 120.0          # above the ground; with hfov 30 deg and 640 px: ~0.1 m per pixel at nadir
  x_m: 0.0                   # position over the ground at t = 0
  y_m: 0.0
  vx_mps: 0.0                # constant drift over the ground (0 = hovering)
  vy_mps: 0.0

ground:
  image: ""                  # an aerial still (e.g. ../../shared/data/images/aero1.jpg); "" = procedural
                             # fields, trees, buildings and roads (no files needed), seeded
  metres_per_pixel: 0.1      # scale of the map image on the ground
  tile: true                 # beyond the map's edge: repeat it (true) or mirror it (false)
  procedural_size_px: 2048   # side of the procedural map, px (2048 x 0.1 m = 205 m)

target:
  image: ""                  # the target patch, front pointing to +x (PNG alpha = its outline);
                             # "" = a procedural red car (4.5 m, not symmetric: bonnet stripe, lights)
  length_m: 4.5              # the patch's width (its forward side) on the ground
  path:                      # a closed loop, driven round and round; the patch turns with the heading
    kind: ellipse            # ellipse | waypoints
    centre_x_m: 0.0          # ellipse: centre and radii
    centre_y_m: -20.0        #   (so the start, the bottom at y = 8 m, is in view of a nadir camera;
                             #   the far side needs ~22 deg of tilt and the ends ~18 deg of pan)
    radius_x_m: 40.0
    radius_y_m: 28.0
    speed_mps: 8.0           # ellipse: mean speed
    speed_variation: 0.3     # ellipse: speed swings +-30 %, twice per lap
    clockwise: true          # ellipse: as the map is drawn; starts at the bottom (largest y)
    waypoints: []            # kind waypoints: >= 3 of {x_m, y_m, speed_mps}; a smooth curve through them,
                             # speed linear between waypoints, e.g.
                             #   - {x_m: -30, y_m: 20, speed_mps: 6}
                             #   - {x_m: 30, y_m: 20, speed_mps: 12}
                             #   - {x_m: 10, y_m: -25, speed_mps: 8}

decoys: []                   # look-alikes: the target's patch, tinted, e.g.
                             #   - {x_m: 12, y_m: 28, heading_deg: 180, tint_bgr: [1.2, 1.1, 0.8]}   parked
                             #   - {follow_path: true, lag_s: 4, tint_bgr: [0.9, 0.9, 1.1]}      behind it
                             # fields: follow_path (false), lag_s (0), x_m, y_m (offset when following),
                             #         heading_deg (parked only), tint_bgr ([1, 1, 1]: gain per channel)

effects:
  illumination:              # slow global drift: I' = gain(t) I + offset(t), sinusoidal
    gain_amplitude: 0.08     # gain = 1 +- this
    offset_amplitude: 0.0    # grey levels
    period_s: 30.0
  vibration:                 # motion-blur bursts (a line kernel at an angle drawn per burst)
    bursts: []               # fixed windows, e.g. [{start_s: 20, duration_s: 1.5}]
    random_bursts_per_min: 0.0
    random_burst_duration_s: 0.5
    kernel_length_px: 9
  noise_sigma: 2.0           # Gaussian sensor noise, grey levels
  drop_probability: 0.0      # share of frames the sensor drops (their ids are skipped)
  occluders: []              # a cloud over the target for a window; fully opaque within radius_m, e.g.
                             #   - {window: {start_s: 20, duration_s: 2}, radius_m: 5}
