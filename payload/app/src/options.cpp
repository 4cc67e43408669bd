#include "options.hpp"

#include <CLI/CLI.hpp>

namespace skytrack::payload {

ParsedOptions parse_options(int argc, const char* const* argv) {
  Options o;
  CLI::App app{
      "skytrack-payload: the on-board peer. Captures frames, tracks the target (ZNCC + Kalman), drives the "
      "gimbal, sends telemetry and sampled frames down over UDP and takes commands, joystick setpoints and "
      "templates from the uplink.\nWithout --config it runs on the built-in defaults: simulated camera and "
      "gimbal, downlink udp:127.0.0.1:14550, uplink udpin:0.0.0.0:14555.",
      "skytrack-payload"};
  app.add_option("--config,-c", o.config_file, "YAML configuration (see config/payload.yaml for every key)")
      ->check(CLI::ExistingFile);
  app.add_option("--camera", o.camera, "camera URI: v4l2:/dev/videoN | file:PATH | images:DIR | sim:[CONFIG] | crop:SOURCE");
  app.add_option("--uplink", o.uplink, "uplink endpoint: udpin:ADDR:PORT | serial:DEV:BAUD | pty:[LINK]");
  app.add_option("--downlink", o.downlink, "downlink endpoint for telemetry and frames: udp:HOST:PORT");
  app.add_option("--key", o.key_file, "signing key file (from `skytrack-gcs keygen`)");
  app.add_option("--signing-state", o.state_file, "file keeping the signing timestamps across restarts");
  app.add_flag("--no-signing", o.no_signing, "accept unsigned uplink frames (signed ones are still checked)");
  app.add_option("--template", o.template_file, "stored template image for autonomous mode");
  app.add_flag("--autostart", o.autostart, "search for the stored template from the first frame");
  app.add_option("--frames-hz", o.frames_hz, "sampled frames per second on the downlink (0 = none)")
      ->check(CLI::Range(0.0, 30.0));
  app.add_option("--stats-interval", o.stats_interval_s, "seconds between counter lines on stderr (0 = only at exit)")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--uplink-bps", o.uplink_bps, "bit rate the uplink sender keeps to (default 57600)")
      ->check(CLI::Range(300.0, 100e6));
  app.add_option("--duration", o.duration_s, "stop after this many seconds (0 = run until SIGINT/SIGTERM)")
      ->check(CLI::Range(0.0, 1e7));
  app.add_option("--truth-csv", o.truth_csv, "with a sim: camera, write the ground truth of every frame here");
  app.add_option("--crop-csv", o.crop_csv,
                 "with a crop: camera, write each frame's window in its source frame here (frame id, source "
                 "index, x, y, width, height, source width, source height)");
  app.add_option("--log-level", o.log_level, "trace | debug | info | warn | error | critical | off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.add_flag("--list-params", o.list_params, "print the MAVLink parameters (name, range, default) and exit");
  app.add_flag("--version", o.show_version, "print the version and exit");
  ParsedOptions out;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    out.output = app.help();
    return out;
  } catch (const CLI::ParseError& e) {
    out.exit_code = 2;
    out.output = std::string{"skytrack-payload: "} + e.what() + "\nRun with --help for the options.\n";
    return out;
  }
  out.options = o;
  return out;
}

FieldErrors apply_options(const Options& o, PayloadConfig& c) {
  if (o.camera) c.camera.uri = *o.camera;
  if (o.uplink) c.links.uplink = *o.uplink;
  if (o.downlink) c.links.downlink = *o.downlink;
  if (o.key_file) c.signing.key_file = *o.key_file;
  if (o.state_file) c.signing.state_file = *o.state_file;
  if (o.no_signing) c.signing.required = false;
  if (o.template_file) {
    c.mode.template_file = *o.template_file;
    c.mode.generate_template_from_sim = false;
  }
  if (o.autostart) c.mode.autostart = true;
  if (o.frames_hz) c.telemetry.frames_hz = *o.frames_hz;
  if (o.stats_interval_s) c.stats.print_interval_s = *o.stats_interval_s;
  if (o.uplink_bps) c.links.uplink_bps = *o.uplink_bps;
  return c.validate();
}

}  // namespace skytrack::payload
