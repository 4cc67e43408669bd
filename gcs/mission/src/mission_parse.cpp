// Mission files through the one config reader: each step's fields are read (types, required fields,
// unknown keys), then the step's validate() ranges are mapped back to their lines.
#include <algorithm>
#include <cctype>

#include "skytrack/gcs/mission/mission.hpp"

namespace skytrack::gcs {

namespace {

using config::Node;

std::string join(const std::vector<std::string_view>& v) {
  std::string out;
  for (auto s : v) out += (out.empty() ? "" : ", ") + std::string{s};
  return out;
}

// A list of N numbers under `key` (absent: nullopt).
template <std::size_t N>
std::optional<std::array<double, N>> read_numbers(const Node& f, std::string_view key) {
  const Node v = f.child(key);
  if (!v.present()) return std::nullopt;
  if (!v.is_sequence() || v.size() != N) {
    v.error("expected a list of " + std::to_string(N) + " numbers");
    return std::nullopt;
  }
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) {
    if (!v.at(i).read_self(out[i])) return std::nullopt;
  }
  return out;
}

std::optional<double> read_optional(const Node& f, std::string_view key) {
  double d = 0;
  if (f.read(key, d)) return d;
  return std::nullopt;
}

Select read_select(const Node& f) {
  Select s;
  f.read("centre_box", s.centre_box);
  if (s.centre_box) {
    s.w = s.h = 48;
    f.read("w", s.w);
    f.read("h", s.h);
    if (f.has("x") || f.has("y")) f.error("give x/y or centre_box, not both");
  } else {
    f.require("x", s.x);
    f.require("y", s.y);
    f.require("w", s.w);
    f.require("h", s.h);
  }
  f.read("timeout_s", s.timeout_s);
  return s;
}

StartTracking read_start_tracking(const Node& f) {
  StartTracking s;
  s.point = read_numbers<2>(f, "point");
  f.read("radius", s.radius);
  s.rectangle = read_numbers<4>(f, "rectangle");
  f.read("timeout_s", s.timeout_s);
  if (!s.point && !s.rectangle && !f.has("point") && !f.has("rectangle")) s.point = std::array<double, 2>{0.5, 0.5};
  return s;
}

PointGimbal read_point_gimbal(const Node& f) {
  PointGimbal s;
  s.pitch_deg = read_optional(f, "pitch_deg");
  s.yaw_deg = read_optional(f, "yaw_deg");
  s.pitch_rate = read_optional(f, "pitch_rate");
  s.yaw_rate = read_optional(f, "yaw_rate");
  f.read("duration_s", s.duration_s);
  f.read("timeout_s", s.timeout_s);
  return s;
}

UploadTemplate read_upload(const Node& f, const std::filesystem::path& base_dir) {
  UploadTemplate s;
  if (std::filesystem::path raw; f.require("path", raw)) {
    s.path = raw.is_absolute() ? raw : base_dir / raw;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(s.path, ec)) f.error("path", "no such file: " + s.path.string());
  }
  f.read("timeout_s", s.timeout_s);
  return s;
}

// The step named `kind` from its fields `f` (absent for "- stop_tracking"); nullopt for an unknown kind.
std::optional<StepAction> read_step(const std::string& kind, const Node& f, const std::filesystem::path& base_dir) {
  if (kind == "wait_for_payload") {
    WaitForPayload s;
    f.read("timeout_s", s.timeout_s);
    return s;
  }
  if (kind == "upload_template") return read_upload(f, base_dir);
  if (kind == "select") return read_select(f);
  if (kind == "start_tracking") return read_start_tracking(f);
  if (kind == "stop_tracking") {
    StopTracking s;
    f.read("timeout_s", s.timeout_s);
    return s;
  }
  if (kind == "point_gimbal") return read_point_gimbal(f);
  if (kind == "set_param") {
    SetParam s;
    f.require("name", s.name);
    f.require("value", s.value);
    f.read("timeout_s", s.timeout_s);
    return s;
  }
  if (kind == "wait_for_state") {
    WaitForState s;
    f.require("state", s.state);
    std::transform(s.state.begin(), s.state.end(), s.state.begin(), [](unsigned char c) { return std::toupper(c); });
    f.read("timeout_s", s.timeout_s);
    return s;
  }
  if (kind == "hold") {
    Hold s;
    f.require("duration_s", s.duration_s);
    return s;
  }
  if (kind == "assert_telemetry") {
    AssertTelemetry s;
    f.require("max_error_px", s.max_error_px);
    f.require("min_percent", s.min_percent);
    f.read("min_samples", s.min_samples);
    return s;
  }
  return std::nullopt;
}

// One element of `steps`: "- kind" or "- kind: {fields}".
void read_step_item(config::Reader& reader, const Node& item, const std::filesystem::path& base_dir, Mission& m) {
  std::string kind;
  if (item.is_scalar()) {
    kind = item.scalar();
  } else if (item.is_map() && item.keys().size() == 1) {
    kind = item.keys().front();
  } else {
    item.error("a step is one key naming it, e.g. '- hold: {duration_s: 10}'");
    return;
  }
  const Node fields = item.child(kind);  // absent for "- stop_tracking"
  if (!fields.expect_map()) return;
  auto action = read_step(kind, fields, base_dir);
  if (!action) {
    item.error("unknown step '" + kind + "' (known: " + join(known_step_kinds()) + ")");
    return;
  }
  reader.add_field_errors(std::visit([](const auto& s) { return s.validate(); }, *action), fields.path());
  m.steps.push_back(Step{std::move(*action), item.line(), kind});
}

expected<Mission, config::ConfigErrors> read(expected<config::Reader, config::ConfigError> reader,
                                             const std::filesystem::path& file, const std::filesystem::path& base_dir) {
  if (!reader) return unexpected(config::ConfigErrors{reader.error()});
  Mission m;
  m.source = file;
  Node root = reader->root();
  root.read("name", m.name);
  if (m.name.empty()) m.name = file.stem().string();
  const Node steps = root.child("steps");
  if (!steps.present()) {
    reader->add_error("steps", 1, "missing: a mission is a map with 'steps' (and optionally 'name')");
  } else if (!steps.is_sequence() || steps.size() == 0) {
    steps.error("must be a non-empty list of steps");
  } else {
    for (std::size_t i = 0; i < steps.size(); ++i) read_step_item(*reader, steps.at(i), base_dir, m);
  }
  reader->refuse_unread();
  if (!reader->ok()) return unexpected(reader->errors());
  return m;
}

}  // namespace

std::vector<std::string_view> known_step_kinds() {
  return {"wait_for_payload", "upload_template", "select", "start_tracking", "stop_tracking",
          "point_gimbal", "set_param", "wait_for_state", "hold", "assert_telemetry"};
}

std::vector<std::string_view> known_tracker_states() {
  return {"IDLE", "ACQUIRING", "TRACKING", "COASTING", "LOST"};
}

expected<Mission, config::ConfigErrors> parse_mission(const std::string& text, const std::filesystem::path& file,
                                                      const std::filesystem::path& base_dir) {
  return read(config::Reader::from_string(text, file.string()), file, base_dir);
}

expected<Mission, config::ConfigErrors> load_mission(const std::filesystem::path& file) {
  return read(config::Reader::from_file(file), file, file.parent_path());
}

std::string Step::describe() const {
  return "line " + std::to_string(line) + " " + kind;
}

}  // namespace skytrack::gcs
