# The simulated camera and gimbal, waiting for an operator (a selection, an uploaded template or a
# CAMERA_TRACK_* command). From the repository root:
#   build/bin/skytrack-payload --config config/payload-sim.yaml
camera:
  uri: "sim:"             # the embedded default world (procedural ground, a car driving a loop)
gimbal:
  backend: sim
tracker:
  preset: defaults
signing:
  key_file: "keys/skytrack.key"   # make it with `skytrack-gcs keygen --out keys/skytrack.key`
