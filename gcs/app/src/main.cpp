// skytrack-gcs: the terminal ground station.
//   console              interactive terminal UI (--view adds the OpenCV window)
//   run MISSION.yaml     scripted operation; exit 0 only when every step succeeded
//   keygen [--out FILE]  a new 32-byte signing key, mode 0600
//   replay SESSION.tlog  telemetry CSV of a recorded session; --frames DIR re-renders frames with overlays
// Errors at start-up are values that name their file and line (exit 2); anything thrown that nobody
// expected is reported by type by guarded_main (exit 70).
#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"
#include "skytrack/gcs/client/station.hpp"
#include "skytrack/gcs/console/console.hpp"
#include "skytrack/gcs/mission/runner.hpp"
#include "skytrack/shared/main_guard.hpp"
#include "skytrack/shared/version.hpp"

namespace {

using skytrack::gcs::GcsConfig;

struct Overrides {
  std::string config_file;
  std::string downlink, uplink, key_file, session_root, session_dir, graphics, video;
  bool no_sign = false;
  bool accept_unsigned = false;
};

skytrack::expected<GcsConfig, std::string> build_config(const Overrides& o) {
  GcsConfig c;
  std::string file = o.config_file;
  if (file.empty() && std::filesystem::exists("config/gcs.yaml")) file = "config/gcs.yaml";
  if (!file.empty()) {
    auto loaded = skytrack::gcs::load_gcs_config(file);
    if (!loaded) return skytrack::unexpected(skytrack::config::to_string(loaded.error()));
    c = *loaded;
  }
  if (!o.downlink.empty()) c.links.downlink = o.downlink;
  if (!o.uplink.empty()) c.links.uplink = o.uplink;
  if (!o.key_file.empty()) c.signing.key_file = o.key_file;
  if (o.no_sign) c.signing.sign_uplink = false;
  if (o.accept_unsigned) c.signing.downlink_require_signed = false;
  if (!o.graphics.empty()) {
    const auto g = skytrack::gcs::console_graphics_from_string(o.graphics);
    if (!g) return skytrack::unexpected("--graphics: unknown mode '" + o.graphics + "' (auto, symbols, sixel)");
    c.console.graphics = *g;
  }
  if (!o.video.empty()) {
    auto source = skytrack::gcs::parse_video_source(o.video);
    if (!source) return skytrack::unexpected("--video: " + source.error());
    c.video.source = *source;
  }
  if (!o.session_root.empty()) c.session.root = o.session_root;
  if (const auto bad = c.validate(); !bad.empty()) {
    return skytrack::unexpected("with the command-line options:\n" +
                                skytrack::config::to_string(skytrack::config::from_field_errors(bad, "")));
  }
  return c;
}

int open_and(const Overrides& o, const std::string& kind,
             const std::function<int(skytrack::gcs::Station&, const GcsConfig&)>& body) {
  auto config = build_config(o);
  if (!config) {
    std::cerr << "skytrack-gcs: bad configuration:\n" << config.error();
    return 2;
  }
  skytrack::SystemClock clock;
  auto station = skytrack::gcs::Station::open(*config, clock, kind, o.session_dir);
  if (!station) {
    std::cerr << "skytrack-gcs: " << station.error() << "\n";
    return 2;
  }
  return body(**station, *config);
}

int run(int argc, char** argv) {
  CLI::App app{"skytrack-gcs: the terminal ground station for the skytrack payload"};
  app.set_version_flag("--version", std::string{skytrack::version_string()});
  app.require_subcommand(1);
  Overrides o;
  app.add_option("-c,--config", o.config_file, "ground station config (default: config/gcs.yaml when present)");
  app.add_option("--downlink", o.downlink, "telemetry/frames endpoint, e.g. udpin:0.0.0.0:14550");
  app.add_option("--uplink", o.uplink, "command endpoint, e.g. udp:127.0.0.1:14555 or serial:/dev/ttyUSB0:57600");
  app.add_option("--key", o.key_file, "signing key file (from keygen); signs the uplink, verifies what comes back");
  app.add_flag("--no-sign", o.no_sign, "do not sign the uplink even when a key is configured");
  app.add_flag("--accept-unsigned", o.accept_unsigned,
               "with a key, accept unsigned frames from the payload (counted, shown as 'downlink unsigned')");
  app.add_option("--session-root", o.session_root, "folder under which session folders are made");
  app.add_option("--session", o.session_dir, "exact session folder to write (default: a new one under the root)");

  auto* console = app.add_subcommand("console", "interactive terminal UI");
  skytrack::gcs::ConsoleOptions console_options;
  bool no_joystick = false;
  console->add_flag("--view", console_options.view, "also open an OpenCV window: drag a box with the mouse to select");
  console->add_flag("--no-joystick", no_joystick, "do not read a joystick");
  console->add_option("--video", o.video,
                      "live video: auto (the stream the payload announces), off (sampled frames only), udp:PORT, "
                      "rtsp://HOST:PORT/PATH (config: video.source)");
  console->add_option("--graphics", o.graphics,
                      "frame drawing: auto (sixels where the terminal has them), symbols, sixel (config: console.graphics)");

  auto* run = app.add_subcommand("run", "run a mission file with no terminal; exit 0 only if every step succeeded");
  std::string mission_file;
  run->add_option("mission", mission_file, "MISSION.yaml")->required();

  auto* keygen = app.add_subcommand("keygen", "write a new 32-byte signing key (mode 0600)");
  std::string key_out = "skytrack.key";
  bool force = false;
  keygen->add_option("-o,--out", key_out, "key file to write")->capture_default_str();
  keygen->add_flag("--force", force, "replace an existing file");

  auto* replay = app.add_subcommand("replay", "telemetry CSV of a recorded session; re-render its frames");
  skytrack::gcs::ReplayOptions replay_options;
  std::string replay_tlog, replay_csv, replay_frames;
  replay->add_option("tlog", replay_tlog, "SESSION.tlog")->required()->check(CLI::ExistingFile);
  replay->add_option("--csv", replay_csv, "write the CSV here instead of stdout");
  replay->add_option("--frames", replay_frames, "write reassembled frames with overlays (PNG) into this folder");
  replay->add_flag("--summary", replay_options.summary, "print message counts instead of CSV");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  {
    if (*keygen) return skytrack::gcs::keygen(key_out, force);
    if (*replay) {
      replay_options.tlog = replay_tlog;
      if (!replay_csv.empty()) replay_options.csv = replay_csv;
      if (!replay_frames.empty()) replay_options.frames = replay_frames;
      return skytrack::gcs::replay(replay_options);
    }
    if (*run) {
      auto mission = skytrack::gcs::load_mission(mission_file);
      if (!mission) {  // refused before anything is sent
        std::cerr << "skytrack-gcs: mission refused:\n" << skytrack::config::to_string(mission.error());
        return 2;
      }
      return open_and(o, "run", [&](skytrack::gcs::Station& station, const GcsConfig&) {
        station.set_on_event([](const std::string& text) { std::cerr << "event: " << text << "\n"; });
        skytrack::gcs::MissionRunner runner{station, std::cout};
        const auto report = runner.run(*mission);
        std::cout << "session: " << station.session().folder().string() << "\n";
        return report.ok ? 0 : 1;
      });
    }
    if (*console) {
      console_options.joystick = !no_joystick;
      return open_and(o, "console", [&](skytrack::gcs::Station& station, const GcsConfig& config) {
        return skytrack::gcs::run_console(station, config, console_options);
      });
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return skytrack::guarded_main("skytrack-gcs", [&] { return run(argc, argv); });
}
