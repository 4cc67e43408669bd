// Mission parsing: yaml-cpp gives every node a mark (0-based line), so each error names its line.
// yaml-cpp throws; everything is caught here and turned into a MissionError (start-up only).
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "skytrack/gcs/mission/mission.hpp"

namespace skytrack::gcs {

namespace {

struct Fail {
  int line;
  std::string message;
};

int line_of(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

std::string join(const std::vector<std::string_view>& v) {
  std::string out;
  for (auto s : v) out += (out.empty() ? "" : ", ") + std::string{s};
  return out;
}

// Reads the fields of one step's map and refuses keys it did not ask for.
class Fields {
 public:
  Fields(const YAML::Node& node, std::string step, int step_line)
      : node_{node}, step_{std::move(step)}, step_line_{step_line} {
    if (node_ && !node_.IsNull() && !node_.IsMap()) {
      throw Fail{line_of(node_), step_ + ": expected a map of fields, got " + kind(node_)};
    }
  }
  bool has(const std::string& key) const { return node_.IsMap() && node_[key]; }

  double number(const std::string& key, std::optional<double> fallback, double lo, double hi) {
    used_.insert(key);
    if (!has(key)) {
      if (fallback) return *fallback;
      throw Fail{step_line_, step_ + ": missing field '" + key + "'"};
    }
    const YAML::Node v = node_[key];
    double d = 0;
    if (!v.IsScalar() || !YAML::convert<double>::decode(v, d) || !std::isfinite(d)) {
      throw Fail{line_of(v), step_ + "." + key + ": expected a number, got " + describe(v)};
    }
    if (d < lo || d > hi) {
      std::ostringstream s;
      s << step_ << "." << key << ": " << d << " not in [" << lo << ", " << hi << "]";
      throw Fail{line_of(v), s.str()};
    }
    return d;
  }
  std::optional<double> optional_number(const std::string& key, double lo, double hi) {
    if (!has(key)) {
      used_.insert(key);
      return std::nullopt;
    }
    return number(key, std::nullopt, lo, hi);
  }
  int integer(const std::string& key, std::optional<int> fallback, int lo, int hi) {
    const double d = number(key, fallback ? std::optional<double>(*fallback) : std::nullopt, lo, hi);
    if (d != std::floor(d)) {
      throw Fail{line_of(node_[key]), step_ + "." + key + ": expected a whole number"};
    }
    return static_cast<int>(d);
  }
  bool boolean(const std::string& key, bool fallback) {
    used_.insert(key);
    if (!has(key)) return fallback;
    bool b = false;
    if (!node_[key].IsScalar() || !YAML::convert<bool>::decode(node_[key], b)) {
      throw Fail{line_of(node_[key]), step_ + "." + key + ": expected true or false, got " +
                                          describe(node_[key])};
    }
    return b;
  }
  std::string text(const std::string& key) {
    used_.insert(key);
    if (!has(key)) throw Fail{step_line_, step_ + ": missing field '" + key + "'"};
    const YAML::Node v = node_[key];
    if (!v.IsScalar()) throw Fail{line_of(v), step_ + "." + key + ": expected text, got " + kind(v)};
    return v.Scalar();
  }
  template <std::size_t N>
  std::optional<std::array<double, N>> numbers(const std::string& key, double lo, double hi) {
    used_.insert(key);
    if (!has(key)) return std::nullopt;
    const YAML::Node v = node_[key];
    if (!v.IsSequence() || v.size() != N) {
      throw Fail{line_of(v), step_ + "." + key + ": expected a list of " + std::to_string(N) + " numbers"};
    }
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) {
      double d = 0;
      if (!v[i].IsScalar() || !YAML::convert<double>::decode(v[i], d) || d < lo || d > hi) {
        std::ostringstream s;
        s << step_ << "." << key << "[" << i << "]: expected a number in [" << lo << ", " << hi << "], got "
          << describe(v[i]);
        throw Fail{line_of(v[i]), s.str()};
      }
      out[i] = d;
    }
    return out;
  }
  // Call last: any key not read is a typo or an unsupported option.
  void refuse_unknown() const {
    if (!node_.IsMap()) return;
    for (const auto& kv : node_) {
      const std::string key = kv.first.Scalar();
      if (!used_.contains(key)) {
        std::string known;
        for (const auto& k : used_) known += (known.empty() ? "" : ", ") + k;
        throw Fail{line_of(kv.first), step_ + ": unknown field '" + key + "' (known: " + known + ")"};
      }
    }
  }

 private:
  static std::string kind(const YAML::Node& n) {
    if (n.IsMap()) return "a map";
    if (n.IsSequence()) return "a list";
    if (n.IsNull()) return "nothing";
    return "'" + n.Scalar() + "'";
  }
  static std::string describe(const YAML::Node& n) { return kind(n); }

  YAML::Node node_;
  std::string step_;
  int step_line_;
  std::set<std::string> used_;
};

constexpr double kMaxTimeS = 24 * 3600.0;

StepAction parse_step(const std::string& kind, const YAML::Node& body, int line,
                      const std::filesystem::path& base_dir) {
  Fields f{body, kind, line};
  StepAction action;
  if (kind == "wait_for_payload") {
    action = WaitForPayload{f.number("timeout_s", 30.0, 0.1, kMaxTimeS)};
  } else if (kind == "upload_template") {
    UploadTemplate s;
    const std::string raw = f.text("path");
    s.path = std::filesystem::path{raw}.is_absolute() ? std::filesystem::path{raw} : base_dir / raw;
    s.timeout_s = f.number("timeout_s", 60.0, 0.1, kMaxTimeS);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(s.path, ec)) {
      throw Fail{line_of(body["path"]), "upload_template.path: no such file: " + s.path.string()};
    }
    action = s;
  } else if (kind == "select") {
    Select s;
    s.centre_box = f.boolean("centre_box", false);
    s.w = f.integer("w", s.centre_box ? std::optional<int>{48} : std::nullopt, 4, 4096);
    s.h = f.integer("h", s.centre_box ? std::optional<int>{48} : std::nullopt, 4, 4096);
    if (s.centre_box) {
      if (f.has("x") || f.has("y")) throw Fail{line, "select: give x/y or centre_box, not both"};
    } else {
      s.x = f.integer("x", std::nullopt, 0, 16384);
      s.y = f.integer("y", std::nullopt, 0, 16384);
    }
    s.timeout_s = f.number("timeout_s", 20.0, 0.1, kMaxTimeS);
    action = s;
  } else if (kind == "start_tracking") {
    StartTracking s;
    s.point = f.numbers<2>("point", 0.0, 1.0);
    s.radius = f.number("radius", 0.05, 0.0, 1.0);
    s.rectangle = f.numbers<4>("rectangle", 0.0, 1.0);
    s.timeout_s = f.number("timeout_s", 10.0, 0.1, kMaxTimeS);
    if (s.point && s.rectangle) throw Fail{line, "start_tracking: give point or rectangle, not both"};
    if (s.rectangle && ((*s.rectangle)[2] <= (*s.rectangle)[0] || (*s.rectangle)[3] <= (*s.rectangle)[1])) {
      throw Fail{line_of(body["rectangle"]), "start_tracking.rectangle: bottom-right must be right of and "
                                             "below top-left"};
    }
    if (!s.point && !s.rectangle) s.point = std::array<double, 2>{0.5, 0.5};
    action = s;
  } else if (kind == "stop_tracking") {
    action = StopTracking{f.number("timeout_s", 10.0, 0.1, kMaxTimeS)};
  } else if (kind == "point_gimbal") {
    PointGimbal s;
    s.pitch_deg = f.optional_number("pitch_deg", -180, 180);
    s.yaw_deg = f.optional_number("yaw_deg", -360, 360);
    s.pitch_rate = f.optional_number("pitch_rate", -1, 1);
    s.yaw_rate = f.optional_number("yaw_rate", -1, 1);
    s.duration_s = f.number("duration_s", 0.0, 0.0, kMaxTimeS);
    s.timeout_s = f.number("timeout_s", 10.0, 0.1, kMaxTimeS);
    const bool angles = s.pitch_deg || s.yaw_deg, rates = s.pitch_rate || s.yaw_rate;
    if (angles == rates) {
      throw Fail{line, "point_gimbal: give angles (pitch_deg/yaw_deg) or rates (pitch_rate/yaw_rate)"};
    }
    if (rates && s.duration_s <= 0) throw Fail{line, "point_gimbal: rates need duration_s > 0"};
    action = s;
  } else if (kind == "set_param") {
    SetParam s;
    s.name = f.text("name");
    if (s.name.empty() || s.name.size() > 16) {
      throw Fail{line_of(body["name"]), "set_param.name: '" + s.name + "' must be 1..16 characters"};
    }
    s.value = f.number("value", std::nullopt, -1e30, 1e30);
    s.timeout_s = f.number("timeout_s", 10.0, 0.1, kMaxTimeS);
    action = s;
  } else if (kind == "wait_for_state") {
    WaitForState s;
    s.state = f.text("state");
    std::transform(s.state.begin(), s.state.end(), s.state.begin(), ::toupper);
    const auto states = known_tracker_states();
    if (std::find(states.begin(), states.end(), s.state) == states.end()) {
      throw Fail{line_of(body["state"]), "wait_for_state.state: unknown state '" + s.state + "' (known: " +
                                             join(states) + ")"};
    }
    s.timeout_s = f.number("timeout_s", 30.0, 0.1, kMaxTimeS);
    action = s;
  } else if (kind == "hold") {
    action = Hold{f.number("duration_s", std::nullopt, 0.0, kMaxTimeS)};
  } else if (kind == "assert_telemetry") {
    AssertTelemetry s;
    s.max_error_px = f.number("max_error_px", std::nullopt, 0.0, 1e5);
    s.min_percent = f.number("min_percent", std::nullopt, 0.0, 100.0);
    s.min_samples = f.integer("min_samples", 5, 1, 1000000);
    action = s;
  } else {
    throw Fail{line, "unknown step '" + kind + "' (known: " + join(known_step_kinds()) + ")"};
  }
  f.refuse_unknown();
  return action;
}

}  // namespace

std::vector<std::string_view> known_step_kinds() {
  return {"wait_for_payload", "upload_template", "select", "start_tracking", "stop_tracking",
          "point_gimbal", "set_param", "wait_for_state", "hold", "assert_telemetry"};
}

std::vector<std::string_view> known_tracker_states() {
  return {"IDLE", "ACQUIRING", "TRACKING", "COASTING", "LOST"};
}

std::string MissionError::to_string() const {
  std::string out = file.string();
  if (line > 0) out += ":" + std::to_string(line);
  return out + ": " + message;
}

expected<Mission, MissionError> parse_mission(const std::string& text, const std::filesystem::path& file,
                                              const std::filesystem::path& base_dir) {
  Mission m;
  m.source = file;
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) throw Fail{line_of(root), "a mission is a map with 'steps' (and optionally 'name')"};
    for (const auto& kv : root) {
      const std::string key = kv.first.Scalar();
      if (key != "name" && key != "steps") {
        throw Fail{line_of(kv.first), "unknown top-level key '" + key + "' (known: name, steps)"};
      }
    }
    if (root["name"]) m.name = root["name"].as<std::string>();
    if (m.name.empty()) m.name = file.stem().string();
    const YAML::Node steps = root["steps"];
    if (!steps) throw Fail{1, "missing 'steps'"};
    if (!steps.IsSequence() || steps.size() == 0) throw Fail{line_of(steps), "'steps' must be a non-empty list"};
    for (const auto& item : steps) {
      const int line = line_of(item);
      std::string kind;
      YAML::Node body;
      if (item.IsScalar()) {
        kind = item.Scalar();  // "- stop_tracking" with all defaults
      } else if (item.IsMap() && item.size() == 1) {
        kind = item.begin()->first.Scalar();
        body = item.begin()->second;
      } else {
        throw Fail{line, "a step is one key naming it, e.g. '- hold: {duration_s: 10}'"};
      }
      m.steps.push_back(Step{parse_step(kind, body, line, base_dir), line, kind});
    }
  } catch (const Fail& f) {
    return unexpected(MissionError{file, f.line, f.message});
  } catch (const YAML::Exception& e) {
    return unexpected(MissionError{file, e.mark.line >= 0 ? e.mark.line + 1 : 0, e.msg});
  }
  return m;
}

expected<Mission, MissionError> load_mission(const std::filesystem::path& file) {
  std::ifstream in{file};
  if (!in) return unexpected(MissionError{file, 0, "cannot read the mission file"});
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_mission(ss.str(), file, file.parent_path());
}

std::string Step::describe() const {
  return "line " + std::to_string(line) + " " + kind;
}

}  // namespace skytrack::gcs
