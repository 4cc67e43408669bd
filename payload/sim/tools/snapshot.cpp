// skytrack-sim-snapshot: writes the sim's target as a stored template (PNG), and optionally a whole
// frame, so an autonomous-mode config can name a template that matches the simulated target.
#include <CLI/CLI.hpp>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <skytrack/shared/main_guard.hpp>
#include <skytrack/shared/version.hpp>
#include <skytrack/sim/config.hpp>
#include <skytrack/sim/simulator.hpp>
#include <string>

namespace {

int run(int argc, char** argv) {
  CLI::App app{"Write the simulated target as a template PNG (what the camera sees, centred, no noise)"};
  std::string config_file;
  std::string out = "sim-template.png";
  std::string frame_out;
  double time_s = 0.0;
  int margin_px = 0;
  std::uint64_t seed = 0;
  bool seed_given = false;
  app.add_option("--config", config_file, "sim config YAML (default: the embedded default world)");
  app.add_option("--out", out, "template PNG to write")->capture_default_str();
  app.add_option("--frame", frame_out, "also write the whole centred frame to this PNG");
  app.add_option("--time", time_s, "simulated time of the snapshot, s")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--margin", margin_px, "pixels of background kept around the target's box")
      ->capture_default_str()
      ->check(CLI::Range(0, 200));
  app.add_option_function<std::uint64_t>(
      "--seed",
      [&](std::uint64_t s) {
        seed = s;
        seed_given = true;
      },
      "override the config's seed");
  app.set_version_flag("--version", std::string{skytrack::version_string()});
  CLI11_PARSE(app, argc, argv);

  skytrack::sim::SimConfig config = skytrack::sim::default_sim_config();
  if (!config_file.empty()) {
    auto loaded = skytrack::sim::load_sim_config(config_file);
    if (!loaded) {
      std::cerr << "skytrack-sim-snapshot: bad sim config:\n" << skytrack::config::to_string(loaded.error());
      return 2;
    }
    config = *loaded;
  }
  if (seed_given) config.seed = seed;
  skytrack::sim::SimError error;
  const cv::Mat patch = skytrack::sim::snapshot_template(config, time_s, margin_px, &error);
  if (patch.empty()) {
    std::cerr << "skytrack-sim-snapshot: " << error.message() << "\n";
    return 1;
  }
  if (!cv::imwrite(out, patch)) {
    std::cerr << "skytrack-sim-snapshot: cannot write " << out << "\n";
    return 1;
  }
  if (!frame_out.empty()) {
    auto sim = skytrack::sim::Simulator::create(config);
    if (!sim) {
      std::cerr << "skytrack-sim-snapshot: " << sim.error().message() << "\n";
      return 1;
    }
    const auto frame = sim->render(0, time_s, sim->centring_angles(time_s));
    if (!cv::imwrite(frame_out, frame.image)) {
      std::cerr << "skytrack-sim-snapshot: cannot write " << frame_out << "\n";
      return 1;
    }
  }
  std::cout << "wrote " << out << " (" << patch.cols << "x" << patch.rows << ")\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return skytrack::guarded_main("skytrack-sim-snapshot", [&] { return run(argc, argv); });
}
