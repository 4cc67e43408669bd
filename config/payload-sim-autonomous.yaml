# Autonomous mode (the paper's first method): a stored template and autostart. The payload finds the
# simulated car on its own from the first frame and keeps tracking with no ground station at all.
#   build/bin/skytrack-payload --config config/payload-sim-autonomous.yaml
# The template is the sim's own car as the camera sees it; it is written at start-up when absent
# (generate_template_from_sim), so nothing binary is kept in the repository.
camera:
  uri: "sim:"
gimbal:
  backend: sim
tracker:
  preset: defaults
mode:
  template: "build/templates/sim-car.png"
  autostart: true
  generate_template_from_sim: true
signing:
  key_file: "keys/skytrack.key"
