#include <skytrack/payload/config.hpp>

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <set>
#include <sstream>

#include "endpoint_syntax.hpp"

namespace skytrack::payload {
namespace {

std::string fmt_num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

void check_range(std::vector<ConfigProblem>& out, const std::string& field, double value, double lo,
                 double hi) {
  if (!(value >= lo && value <= hi)) {
    out.push_back({field, "must be between " + fmt_num(lo) + " and " + fmt_num(hi) + " (got " +
                              fmt_num(value) + ")"});
  }
}

// Walks one YAML map: each key read is marked, the rest are reported as unknown.
class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string prefix, std::vector<ConfigProblem>& problems)
      : node_{node}, prefix_{std::move(prefix)}, problems_{problems} {
    if (node_ && !node_.IsNull() && !node_.IsMap()) {
      problems_.push_back({prefix_.empty() ? "(top level)" : prefix_.substr(0, prefix_.size() - 1),
                           "must be a map of keys", line(node_)});
      valid_ = false;
    }
  }
  ~MapReader() {
    if (!valid_ || !node_ || !node_.IsMap()) return;
    for (const auto& kv : node_) {
      const auto key = kv.first.as<std::string>("");
      if (!seen_.contains(key)) {
        problems_.push_back({prefix_ + key, "unknown key", line(kv.first)});
      }
    }
  }
  MapReader(const MapReader&) = delete;
  MapReader& operator=(const MapReader&) = delete;

  template <typename T>
  void read(const std::string& key, T& into, const char* type_name) {
    seen_.insert(key);
    if (!valid_) return;
    const YAML::Node v = node_[key];
    if (!v) return;
    try {
      into = v.as<T>();
    } catch (const YAML::Exception&) {
      problems_.push_back({prefix_ + key, std::string{"must be "} + type_name, line(v)});
    }
  }
  void read_int(const std::string& key, int& into) { read(key, into, "an integer"); }
  void read_double(const std::string& key, double& into) { read(key, into, "a number"); }
  void read_bool(const std::string& key, bool& into) { read(key, into, "true or false"); }
  void read_string(const std::string& key, std::string& into) {
    seen_.insert(key);
    if (!valid_) return;
    const YAML::Node v = node_[key];
    if (!v) return;
    if (!v.IsScalar()) {
      problems_.push_back({prefix_ + key, "must be a string", line(v)});
      return;
    }
    into = v.as<std::string>();
  }
  // A sub-section kept as YAML text for the library that owns it.
  void read_raw(const std::string& key, std::string& into) {
    seen_.insert(key);
    if (!valid_) return;
    const YAML::Node v = node_[key];
    if (!v || v.IsNull()) return;
    if (!v.IsMap()) {
      problems_.push_back({prefix_ + key, "must be a map of keys", line(v)});
      return;
    }
    YAML::Emitter e;
    e << v;
    into = e.c_str();
  }
  [[nodiscard]] YAML::Node child(const std::string& key) {
    seen_.insert(key);
    return valid_ ? node_[key] : YAML::Node{};
  }
  [[nodiscard]] std::string prefix() const { return prefix_; }
  [[nodiscard]] int line_of(const std::string& key) const {
    return valid_ && node_[key] ? line(node_[key]) : 0;
  }

 private:
  static int line(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }
  YAML::Node node_;
  std::string prefix_;
  std::vector<ConfigProblem>& problems_;
  std::set<std::string> seen_;
  bool valid_ = true;
};

// Lines of each field as read, so validate()'s problems can carry them too.
using LineMap = std::vector<std::pair<std::string, int>>;

void fill(const YAML::Node& root, PayloadConfig& c, std::vector<ConfigProblem>& problems,
          LineMap& lines) {
  MapReader top{root, "", problems};
  top.read_int("system_id", c.system_id);
  top.read_int("camera_component", c.camera_component);
  top.read_int("gimbal_component", c.gimbal_component);
  top.read_raw("gimbal", c.gimbal_yaml);
  top.read_raw("tracker", c.tracker_yaml);
  const auto note = [&lines](const MapReader& r, const std::string& key) {
    lines.emplace_back(r.prefix() + key, r.line_of(key));
  };
  for (const char* k : {"system_id", "camera_component", "gimbal_component"}) note(top, k);
  {
    MapReader r{top.child("camera"), "camera.", problems};
    r.read_string("uri", c.camera.uri);
    r.read_double("fov_h_deg", c.camera.fov_h_deg);
    r.read_int("capture_timeout_ms", c.camera.capture_timeout_ms);
    for (const char* k : {"uri", "fov_h_deg", "capture_timeout_ms"}) note(r, k);
  }
  {
    MapReader r{top.child("mode"), "mode.", problems};
    r.read_string("template", c.mode.template_file);
    r.read_bool("autostart", c.mode.autostart);
    r.read_bool("generate_template_from_sim", c.mode.generate_template_from_sim);
    for (const char* k : {"template", "autostart", "generate_template_from_sim"}) note(r, k);
  }
  {
    MapReader r{top.child("links"), "links.", problems};
    r.read_string("downlink", c.links.downlink);
    r.read_string("uplink", c.links.uplink);
    for (const char* k : {"downlink", "uplink"}) note(r, k);
  }
  {
    MapReader r{top.child("signing"), "signing.", problems};
    r.read_bool("required", c.signing.required);
    r.read_string("key_file", c.signing.key_file);
    r.read_string("state_file", c.signing.state_file);
    for (const char* k : {"required", "key_file", "state_file"}) note(r, k);
  }
  {
    MapReader r{top.child("telemetry"), "telemetry.", problems};
    auto& t = c.telemetry;
    r.read_double("heartbeat_hz", t.heartbeat_hz);
    r.read_double("attitude_hz", t.attitude_hz);
    r.read_double("manager_status_hz", t.manager_status_hz);
    r.read_double("tracking_status_hz", t.tracking_status_hz);
    r.read_double("tracker_status_hz", t.tracker_status_hz);
    r.read_double("frames_hz", t.frames_hz);
    r.read_int("frame_jpeg_quality", t.frame_jpeg_quality);
    r.read_int("frame_max_width", t.frame_max_width);
    for (const char* k : {"heartbeat_hz", "attitude_hz", "manager_status_hz", "tracking_status_hz",
                          "tracker_status_hz", "frames_hz", "frame_jpeg_quality", "frame_max_width"})
      note(r, k);
  }
  {
    MapReader r{top.child("watchdogs"), "watchdogs.", problems};
    r.read_int("gcs_timeout_ms", c.watchdogs.gcs_timeout_ms);
    r.read_int("setpoint_timeout_ms", c.watchdogs.setpoint_timeout_ms);
    for (const char* k : {"gcs_timeout_ms", "setpoint_timeout_ms"}) note(r, k);
  }
  {
    MapReader r{top.child("frame_buffer"), "frame_buffer.", problems};
    r.read_int("frames", c.frame_buffer.frames);
    r.read_double("max_target_speed_px_s", c.frame_buffer.max_target_speed_px_s);
    r.read_int("min_window_px", c.frame_buffer.min_window_px);
    for (const char* k : {"frames", "max_target_speed_px_s", "min_window_px"}) note(r, k);
  }
  {
    MapReader r{top.child("stats"), "stats.", problems};
    r.read_double("print_interval_s", c.stats.print_interval_s);
    note(r, "print_interval_s");
  }
}

}  // namespace

std::vector<ConfigProblem> validate(const PayloadConfig& c) {
  std::vector<ConfigProblem> p;
  check_range(p, "system_id", c.system_id, 1, 254);
  check_range(p, "camera_component", c.camera_component, 1, 254);
  check_range(p, "gimbal_component", c.gimbal_component, 1, 254);
  if (c.camera_component == c.gimbal_component) {
    p.push_back({"gimbal_component", "must differ from camera_component"});
  }
  if (c.camera.uri.empty()) p.push_back({"camera.uri", "must not be empty"});
  if (c.camera.fov_h_deg != 0.0) check_range(p, "camera.fov_h_deg", c.camera.fov_h_deg, 1, 170);
  check_range(p, "camera.capture_timeout_ms", c.camera.capture_timeout_ms, 10, 60000);
  if (c.mode.autostart && c.mode.template_file.empty()) {
    p.push_back({"mode.autostart", "needs mode.template (a stored template image)"});
  }
  if (c.mode.generate_template_from_sim && c.camera.uri.rfind("sim:", 0) != 0) {
    p.push_back({"mode.generate_template_from_sim", "only with a sim: camera"});
  }
  if (auto why = endpoint_syntax_problem(c.links.downlink, false)) {
    p.push_back({"links.downlink", *why});
  }
  if (auto why = endpoint_syntax_problem(c.links.uplink, true)) p.push_back({"links.uplink", *why});
  const auto& t = c.telemetry;
  check_range(p, "telemetry.heartbeat_hz", t.heartbeat_hz, 0.1, 10);
  check_range(p, "telemetry.attitude_hz", t.attitude_hz, 0, 100);
  check_range(p, "telemetry.manager_status_hz", t.manager_status_hz, 0, 100);
  check_range(p, "telemetry.tracking_status_hz", t.tracking_status_hz, 0, 100);
  check_range(p, "telemetry.tracker_status_hz", t.tracker_status_hz, 0, 100);
  check_range(p, "telemetry.frames_hz", t.frames_hz, 0, 30);
  check_range(p, "telemetry.frame_jpeg_quality", t.frame_jpeg_quality, 1, 100);
  check_range(p, "telemetry.frame_max_width", t.frame_max_width, 16, 4096);
  check_range(p, "watchdogs.gcs_timeout_ms", c.watchdogs.gcs_timeout_ms, 100, 600000);
  check_range(p, "watchdogs.setpoint_timeout_ms", c.watchdogs.setpoint_timeout_ms, 10, 60000);
  check_range(p, "frame_buffer.frames", c.frame_buffer.frames, 1, 1000);
  check_range(p, "frame_buffer.max_target_speed_px_s", c.frame_buffer.max_target_speed_px_s, 0, 10000);
  check_range(p, "frame_buffer.min_window_px", c.frame_buffer.min_window_px, 0, 4096);
  check_range(p, "stats.print_interval_s", c.stats.print_interval_s, 0, 3600);
  return p;
}

std::string describe(const std::vector<ConfigProblem>& problems, const std::filesystem::path& file) {
  std::string out;
  for (const auto& pr : problems) {
    if (!file.empty()) out += file.string() + ":";
    if (pr.line > 0) out += std::to_string(pr.line) + ":";
    if (!out.empty() && out.back() == ':') out += " ";
    out += pr.field + ": " + pr.message + "\n";
  }
  return out;
}

expected<PayloadConfig, std::vector<ConfigProblem>> parse_config(const std::string& yaml_text,
                                                                 const std::filesystem::path& origin) {
  PayloadConfig c;
  c.source = origin;
  std::vector<ConfigProblem> problems;
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    problems.push_back({"(syntax)", e.msg, e.mark.line >= 0 ? e.mark.line + 1 : 0});
    return unexpected(problems);
  }
  LineMap lines;
  fill(root, c, problems, lines);
  for (auto pr : validate(c)) {
    for (const auto& [field, line] : lines) {
      if (field == pr.field) pr.line = line;
    }
    problems.push_back(pr);
  }
  if (!problems.empty()) return unexpected(problems);
  return c;
}

expected<PayloadConfig, std::vector<ConfigProblem>> load_config(const std::filesystem::path& file) {
  std::ifstream in{file};
  if (!in) {
    return unexpected(std::vector<ConfigProblem>{{"(file)", "cannot open " + file.string()}});
  }
  std::stringstream text;
  text << in.rdbuf();
  return parse_config(text.str(), file);
}

}  // namespace skytrack::payload
