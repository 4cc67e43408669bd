#include <skytrack/payload/config.hpp>

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <skytrack/gimbal/params.hpp>
#include <skytrack/payload/tunables.hpp>

#include "endpoint_syntax.hpp"
#include "yaml_reader.hpp"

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


void fill_axis_limits(const YAML::Node& node, const std::string& prefix, gimbal::AxisLimits& a,
                      std::vector<ConfigProblem>& problems) {
  MapReader r{node, prefix, problems};
  r.read_double("min_rad", a.min_rad);
  r.read_double("max_rad", a.max_rad);
  r.read_double("max_rate_rads", a.max_rate_rads);
  r.read_double("max_accel_rads2", a.max_accel_rads2);
}

template <class AxisConfig>
void fill_node_axis(const YAML::Node& node, const std::string& prefix, AxisConfig& a,
                    std::vector<ConfigProblem>& problems) {
  MapReader r{node, prefix, problems};
  r.read_int("node", a.node);
  r.read_bool("invert", a.invert);
  r.read("zero_count", a.zero_count, "an integer");
}

void fill_gimbal(const YAML::Node& node, PayloadConfig& c, std::vector<ConfigProblem>& problems) {
  MapReader r{node, "gimbal.", problems};
  auto& g = c.gimbal;
  std::string backend{gimbal::to_string(g.backend)};
  r.read_string("backend", backend);
  if (auto b = gimbal::parse_backend(backend)) {
    g.backend = *b;
  } else {
    r.problem("backend", "must be sim, faulhaber-serial or canopen (got \"" + backend + "\")");
  }
  r.read_double("encoder_rad_per_count", g.encoder_rad_per_count);
  std::string role = c.gimbal_role.role == GimbalRole::manager ? "manager" : "device";
  r.read_string("role", role);
  if (role == "manager" || role == "device") {
    c.gimbal_role.role = role == "manager" ? GimbalRole::manager : GimbalRole::device;
  } else {
    r.problem("role", "must be manager or device (got \"" + role + "\")");
  }
  {
    MapReader m{r.child("manager"), "gimbal.manager.", problems};
    m.read_int("system", c.gimbal_role.manager_system);
    m.read_int("component", c.gimbal_role.manager_component);
  }
  fill_axis_limits(r.child("pan"), "gimbal.pan.", g.pan, problems);
  fill_axis_limits(r.child("tilt"), "gimbal.tilt.", g.tilt, problems);
  {
    MapReader s{r.child("sim"), "gimbal.sim.", problems};
    s.read_double("command_delay_s", g.sim.command_delay_s);
    s.read_double("measurement_delay_s", g.sim.measurement_delay_s);
    s.read_double("initial_pan_rad", g.sim.initial_pan_rad);
    s.read_double("initial_tilt_rad", g.sim.initial_tilt_rad);
  }
  {
    MapReader f{r.child("faulhaber"), "gimbal.faulhaber.", problems};
    auto& x = g.faulhaber;
    f.read_string("device", x.device);
    f.read_int("baud", x.baud);
    fill_node_axis(f.child("pan"), "gimbal.faulhaber.pan.", x.pan, problems);
    fill_node_axis(f.child("tilt"), "gimbal.faulhaber.tilt.", x.tilt, problems);
    f.read_int("reply_timeout_ms", x.reply_timeout_ms);
    f.read_int("lost_after_timeouts", x.lost_after_timeouts);
    f.read_int("cycle_ms", x.cycle_ms);
    f.read_int("retry_ms", x.retry_ms);
    f.read_int("status_every", x.status_every);
  }
  {
    MapReader k{r.child("canopen"), "gimbal.canopen.", problems};
    auto& x = g.canopen;
    k.read_string("interface", x.interface);
    fill_node_axis(k.child("pan"), "gimbal.canopen.pan.", x.pan, problems);
    fill_node_axis(k.child("tilt"), "gimbal.canopen.tilt.", x.tilt, problems);
    k.read_int("sdo_timeout_ms", x.sdo_timeout_ms);
    k.read_int("lost_after_timeouts", x.lost_after_timeouts);
    k.read_int("heartbeat_period_ms", x.heartbeat_period_ms);
    k.read_int("heartbeat_timeout_ms", x.heartbeat_timeout_ms);
    k.read_int("tpdo", x.tpdo);
    k.read_int("cycle_ms", x.cycle_ms);
    k.read("profile_velocity_cps", x.profile_velocity_cps, "a positive integer");
    k.read("profile_accel_cps2", x.profile_accel_cps2, "a positive integer");
  }
  {
    MapReader k{r.child("control"), "gimbal.control.", problems};
    for (const auto& name : k.keys()) {
      double v = std::nan("");
      k.read_double(name, v);  // a wrong type is a problem already, and v stays NaN
      if (std::isnan(v)) continue;
      if (!gimbal::find_param(name)) {
        k.problem(name, "unknown control parameter");
      } else if (auto set = gimbal::set_param(c.control, name, v); !set) {
        k.problem(name, std::string{gimbal::to_string(set.error())});
      }
    }
  }
}

void fill_tracker(const YAML::Node& node, PayloadConfig& c, std::vector<ConfigProblem>& problems) {
  MapReader r{node, "tracker.", problems};
  r.read_string("preset", c.tracker.preset);
  if (c.tracker.preset == "paper") {
    c.tracker.params = tracking::Params::paper();
  } else if (c.tracker.preset == "defaults") {
    c.tracker.params = tracking::Params::defaults();
  } else {
    r.problem("preset", "must be defaults or paper (got \"" + c.tracker.preset + "\")");
  }
  for (const auto& t : tracker_tunables()) {
    const std::string key{t.key};
    double v = get(c.tracker.params, t);
    const bool integer = std::holds_alternative<int tracking::Params::*>(t.member);
    if (integer) {
      int iv = static_cast<int>(v);
      r.read_int(key, iv);
      v = iv;
    } else {
      r.read_double(key, v);
    }
    set(c.tracker.params, t, v);
  }
}

// Lines of each field as read, so validate()'s problems can carry them too.
using LineMap = std::vector<std::pair<std::string, int>>;

void fill_video(const YAML::Node& node, video::VideoConfig& v, std::vector<ConfigProblem>& problems, LineMap& lines) {
  MapReader r{node, "video.", problems};
  r.read_bool("enabled", v.enabled);
  std::string transport{video::to_string(v.transport)};
  r.read_string("transport", transport);
  if (transport == "udp" || transport == "rtsp") {
    v.transport = transport == "udp" ? video::Transport::udp : video::Transport::rtsp;
  } else {
    r.problem("transport", "must be udp or rtsp (got \"" + transport + "\")");
  }
  r.read_string("udp_host", v.udp_host);
  r.read_int("udp_port", v.udp_port);
  r.read_string("rtsp_address", v.rtsp_address);
  r.read_int("rtsp_port", v.rtsp_port);
  r.read_string("rtsp_path", v.rtsp_path);
  r.read_int("rtsp_max_clients", v.rtsp_max_clients);
  r.read_int("width", v.width_px);
  r.read_int("height", v.height_px);
  r.read_double("fps", v.fps);
  r.read_int("bitrate_kbps", v.bitrate_kbps);
  r.read_double("keyframe_interval_s", v.keyframe_interval_s);
  r.read_bool("burn_in", v.burn_in);
  for (const char* k : {"enabled", "transport", "udp_host", "udp_port", "rtsp_address", "rtsp_port", "rtsp_path",
                        "rtsp_max_clients", "width", "height", "fps", "bitrate_kbps", "keyframe_interval_s", "burn_in"}) {
    lines.emplace_back(r.prefix() + k, r.line_of(k));
  }
}

void fill(const YAML::Node& root, PayloadConfig& c, std::vector<ConfigProblem>& problems,
          LineMap& lines) {
  MapReader top{root, "", problems};
  top.read_int("system_id", c.system_id);
  top.read_int("camera_component", c.camera_component);
  top.read_int("gimbal_component", c.gimbal_component);
  fill_gimbal(top.child("gimbal"), c, problems);
  fill_tracker(top.child("tracker"), c, problems);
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
    r.read_double("uplink_bps", c.links.uplink_bps);
    for (const char* k : {"downlink", "uplink", "uplink_bps"}) note(r, k);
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
  fill_video(top.child("video"), c.video, problems, lines);
  {
    MapReader r{top.child("stats"), "stats.", problems};
    r.read_double("print_interval_s", c.stats.print_interval_s);
    note(r, "print_interval_s");
  }
}

// The line of a dotted path in the document, or of its deepest present parent.
int line_of_path(const YAML::Node& root, const std::string& path) {
  YAML::Node node = root;
  int line = 0;
  std::stringstream parts{path};
  std::string part;
  while (std::getline(parts, part, '.')) {
    if (!node.IsMap()) break;
    const YAML::Node next = node[part];
    if (!next) break;
    node = next;
    line = MapReader::line(node);
  }
  return line;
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
  check_range(p, "links.uplink_bps", c.links.uplink_bps, 300, 100e6);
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
  for (const auto& e : c.gimbal.problems()) p.push_back({e.field, e.message});
  for (const auto& e : c.video.problems()) p.push_back({e.field, e.message});
  check_range(p, "gimbal.manager.system", c.gimbal_role.manager_system, 0, 254);
  check_range(p, "gimbal.manager.component", c.gimbal_role.manager_component, 1, 254);
  if (c.gimbal_role.role == GimbalRole::device && c.gimbal_role.manager_component == c.gimbal_component &&
      (c.gimbal_role.manager_system == 0 || c.gimbal_role.manager_system == c.system_id)) {
    p.push_back({"gimbal.manager.component", "is the gimbal itself: the manager is another component"});
  }
  if (auto bad = gimbal::validate(c.control); !bad) {
    auto field = bad.error().field;
    if (field.rfind("control.", 0) == 0) field = "gimbal." + field;
    p.push_back({field, bad.error().message});
  }
  if (auto bad = c.tracker.params.validate()) {
    const auto colon = bad->find(':');
    if (colon != std::string::npos) {
      p.push_back({"tracker." + bad->substr(0, colon), bad->substr(std::min(bad->size(), colon + 2))});
    } else {
      p.push_back({"tracker", *bad});
    }
  }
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
    if (pr.line == 0) pr.line = line_of_path(root, pr.field);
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
