#pragma once
// skytrack-payload's command line: every option overrides one config field; parse_options() never
// exits the process itself (main does), so tests can check the refusals.
#include <optional>
#include <string>
#include <vector>

#include <skytrack/payload/config.hpp>

namespace skytrack::payload {

struct Options {
  std::string config_file;          // empty: the built-in defaults (simulated camera and gimbal)
  std::optional<std::string> camera;
  std::optional<std::string> uplink;
  std::optional<std::string> downlink;
  std::optional<std::string> key_file;
  std::optional<std::string> state_file;
  bool no_signing = false;
  std::optional<std::string> template_file;
  bool autostart = false;
  std::optional<double> frames_hz;
  std::optional<double> stats_interval_s;
  std::optional<double> uplink_bps;
  double duration_s = 0.0;          // 0 = until SIGINT/SIGTERM
  std::string truth_csv;            // sim: camera only: ground truth per frame
  std::string crop_csv;             // crop: camera only: where each frame's window lay in its source frame
  std::string log_level = "info";
  bool list_params = false;
  bool show_version = false;
};

struct ParsedOptions {
  std::optional<Options> options;   // nullopt: exit with `exit_code` after printing `output`
  int exit_code = 0;
  std::string output;               // --help text, or the error naming the bad option
};

[[nodiscard]] ParsedOptions parse_options(int argc, const char* const* argv);
// Applies the overrides; returns the config's problems afterwards (empty = valid).
[[nodiscard]] FieldErrors apply_options(const Options& o, PayloadConfig& config);

}  // namespace skytrack::payload
