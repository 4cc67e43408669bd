#include <skytrack/payload/config.hpp>

#include <cmath>

#include <skytrack/camera/uri.hpp>
#include <skytrack/gimbal/params.hpp>
#include <skytrack/payload/tunables.hpp>
#include <skytrack/shared/endpoint.hpp>
#include <skytrack/shared/stats_interval.hpp>

namespace skytrack::payload {
namespace {

using config::Node;

void read_axis_limits(const Node& n, gimbal::AxisLimits& a) {
  if (!n.expect_map()) return;
  n.read("min_rad", a.min_rad);
  n.read("max_rad", a.max_rad);
  n.read("max_rate_rads", a.max_rate_rads);
  n.read("max_accel_rads2", a.max_accel_rads2);
}

template <class AxisConfig>
void read_node_axis(const Node& n, AxisConfig& a) {
  if (!n.expect_map()) return;
  n.read("node", a.node);
  n.read("invert", a.invert);
  n.read("zero_count", a.zero_count);
}

void read_faulhaber(const Node& n, gimbal::FaulhaberConfig& x) {
  if (!n.expect_map()) return;
  n.read("device", x.device);
  n.read("baud", x.baud);
  read_node_axis(n.child("pan"), x.pan);
  read_node_axis(n.child("tilt"), x.tilt);
  n.read("reply_timeout_ms", x.reply_timeout_ms);
  n.read("lost_after_timeouts", x.lost_after_timeouts);
  n.read("cycle_ms", x.cycle_ms);
  n.read("retry_ms", x.retry_ms);
  n.read("status_every", x.status_every);
}

void read_canopen(const Node& n, gimbal::CanopenConfig& x) {
  if (!n.expect_map()) return;
  n.read("interface", x.interface);
  read_node_axis(n.child("pan"), x.pan);
  read_node_axis(n.child("tilt"), x.tilt);
  n.read("sdo_timeout_ms", x.sdo_timeout_ms);
  n.read("lost_after_timeouts", x.lost_after_timeouts);
  n.read("heartbeat_period_ms", x.heartbeat_period_ms);
  n.read("heartbeat_timeout_ms", x.heartbeat_timeout_ms);
  n.read("tpdo", x.tpdo);
  n.read("cycle_ms", x.cycle_ms);
  n.read("profile_velocity_cps", x.profile_velocity_cps);
  n.read("profile_accel_cps2", x.profile_accel_cps2);
}

// gimbal.control: GMB_* parameter names as keys, each checked against the parameter table.
void read_control(const Node& n, gimbal::ControlParams& control) {
  if (!n.expect_map()) return;
  for (const auto& name : n.keys()) {
    double v = 0;
    if (!n.read(name, v)) continue;  // a wrong type is an error already
    if (!gimbal::find_param(name)) {
      n.error(name, "unknown control parameter");
    } else if (auto set = gimbal::set_param(control, name, v); !set) {
      n.error(name, std::string{gimbal::to_string(set.error())});
    }
  }
}

void read_gimbal(const Node& n, PayloadConfig& c) {
  if (!n.expect_map()) return;
  auto& g = c.gimbal;
  (void)n.read_choice("backend", g.backend, gimbal::kBackendNames);
  n.read("encoder_rad_per_count", g.encoder_rad_per_count);
  (void)n.read_choice("role", c.gimbal_role.role, kGimbalRoleNames);
  if (const Node m = n.child("manager"); m.expect_map()) {
    m.read("system", c.gimbal_role.manager_system);
    m.read("component", c.gimbal_role.manager_component);
  }
  read_axis_limits(n.child("pan"), g.pan);
  read_axis_limits(n.child("tilt"), g.tilt);
  if (const Node s = n.child("sim"); s.expect_map()) {
    s.read("command_delay_s", g.sim.command_delay_s);
    s.read("measurement_delay_s", g.sim.measurement_delay_s);
    s.read("initial_pan_rad", g.sim.initial_pan_rad);
    s.read("initial_tilt_rad", g.sim.initial_tilt_rad);
  }
  read_faulhaber(n.child("faulhaber"), g.faulhaber);
  read_canopen(n.child("canopen"), g.canopen);
  read_control(n.child("control"), c.control);
}

// tracker: a preset, then any tracking::Params field by its tunable key.
void read_tracker(const Node& n, TrackerSection& t) {
  if (!n.expect_map()) return;
  if (n.read_choice("preset", t.preset, {{"defaults", std::string{"defaults"}}, {"paper", std::string{"paper"}}})) {
    t.params = t.preset == "paper" ? tracking::Params::paper() : tracking::Params::defaults();
  }
  for (const auto& tunable : tracker_tunables()) {
    const std::string_view key = tunable.key;
    if (std::holds_alternative<int tracking::Params::*>(tunable.member)) {
      if (int v = 0; n.read(key, v)) set(t.params, tunable, v);
    } else if (double v = 0; n.read(key, v)) {
      set(t.params, tunable, v);
    }
  }
}

void read_links_and_signing(const Node& root, PayloadConfig& c) {
  if (const Node r = root.child("links"); r.expect_map()) {
    r.read("downlink", c.links.downlink);
    r.read("uplink", c.links.uplink);
    r.read("uplink_bps", c.links.uplink_bps);
  }
  if (const Node r = root.child("signing"); r.expect_map()) {
    r.read("required", c.signing.required);
    r.read("key_file", c.signing.key_file);
    r.read("state_file", c.signing.state_file);
  }
}

void read_telemetry(const Node& r, TelemetrySection& t) {
  if (!r.expect_map()) return;
  r.read("heartbeat_hz", t.heartbeat_hz);
  r.read("attitude_hz", t.attitude_hz);
  r.read("manager_status_hz", t.manager_status_hz);
  r.read("tracking_status_hz", t.tracking_status_hz);
  r.read("tracker_status_hz", t.tracker_status_hz);
  r.read("frames_hz", t.frames_hz);
  r.read("frame_jpeg_quality", t.frame_jpeg_quality);
  r.read("frame_max_width", t.frame_max_width);
}

void read_video(const Node& r, video::VideoConfig& v) {
  if (!r.expect_map()) return;
  r.read("enabled", v.enabled);
  (void)r.read_choice("transport", v.transport, video::kTransportNames);
  r.read("udp_host", v.udp_host);
  r.read("udp_port", v.udp_port);
  r.read("rtsp_address", v.rtsp_address);
  r.read("rtsp_port", v.rtsp_port);
  r.read("rtsp_path", v.rtsp_path);
  r.read("rtsp_max_clients", v.rtsp_max_clients);
  r.read("width", v.width_px);
  r.read("height", v.height_px);
  r.read("fps", v.fps);
  r.read("bitrate_kbps", v.bitrate_kbps);
  r.read("keyframe_interval_s", v.keyframe_interval_s);
  r.read("burn_in", v.burn_in);
}

void read_config(Node root, PayloadConfig& c) {
  root.read("system_id", c.system_id);
  root.read("camera_component", c.camera_component);
  root.read("gimbal_component", c.gimbal_component);
  read_gimbal(root.child("gimbal"), c);
  read_tracker(root.child("tracker"), c.tracker);
  if (const Node r = root.child("camera"); r.expect_map()) {
    r.read("uri", c.camera.uri);
    r.read("fov_h_deg", c.camera.fov_h_deg);
    r.read("capture_timeout_ms", c.camera.capture_timeout_ms);
  }
  if (const Node r = root.child("mode"); r.expect_map()) {
    r.read("template", c.mode.template_file);
    r.read("autostart", c.mode.autostart);
    r.read("generate_template_from_sim", c.mode.generate_template_from_sim);
  }
  read_links_and_signing(root, c);
  read_telemetry(root.child("telemetry"), c.telemetry);
  if (const Node r = root.child("watchdogs"); r.expect_map()) {
    r.read("gcs_timeout_ms", c.watchdogs.gcs_timeout_ms);
    r.read("setpoint_timeout_ms", c.watchdogs.setpoint_timeout_ms);
  }
  if (const Node r = root.child("frame_buffer"); r.expect_map()) {
    if (r.has("frames")) {  // known, so refused by this reason alone
      (void)r.child("frames");
      r.error("frames", "the ring is bounded by time and bytes now, not a count: use keep_s, recent_s and max_mib");
    }
    r.read("keep_s", c.frame_buffer.keep_s);
    r.read("recent_s", c.frame_buffer.recent_s);
    r.read("max_mib", c.frame_buffer.max_mib);
    r.read("max_target_speed_px_s", c.frame_buffer.max_target_speed_px_s);
    r.read("min_window_px", c.frame_buffer.min_window_px);
  }
  read_video(root.child("video"), c.video);
  if (const Node r = root.child("stats"); r.expect_map()) r.read("print_interval_s", c.stats.print_interval_s);
}

// udp:/udpin: anywhere; serial:/pty: only where `may_be_serial` (the downlink carries datagrams).
void check_endpoint(FieldErrors& out, const std::string& field, const std::string& text, bool may_be_serial) {
  const auto spec = link::parse_endpoint(text);
  if (!spec) {
    out.push_back({field, spec.error().message});
  } else if (!may_be_serial && (spec->kind == link::EndpointKind::serial || spec->kind == link::EndpointKind::pty)) {
    out.push_back({field, "this link must be UDP (got \"" + text + "\")"});
  }
}

void validate_identity_camera_mode(const PayloadConfig& c, FieldErrors& p) {
  check_range(p, "system_id", c.system_id, 1, 254);
  check_range(p, "camera_component", c.camera_component, 1, 254);
  check_range(p, "gimbal_component", c.gimbal_component, 1, 254);
  if (c.camera_component == c.gimbal_component) p.push_back({"gimbal_component", "must differ from camera_component"});
  if (c.camera.uri.empty()) {
    p.push_back({"camera.uri", "must not be empty"});
  } else if (auto uri = camera::parse_camera_uri(c.camera.uri); !uri) {
    p.push_back({"camera.uri", uri.error().detail});
  } else if (auto options = camera::apply_query(*uri, c.camera.uri, {}); !options) {
    p.push_back({"camera.uri", options.error().detail});  // e.g. a crop: window over the size limit
  }
  if (c.camera.fov_h_deg != 0.0) check_range(p, "camera.fov_h_deg", c.camera.fov_h_deg, 1, 170);
  check_range(p, "camera.capture_timeout_ms", c.camera.capture_timeout_ms, 10, 60000);
  if (c.mode.autostart && c.mode.template_file.empty()) {
    p.push_back({"mode.autostart", "needs mode.template (a stored template image)"});
  }
  if (c.mode.generate_template_from_sim && c.camera.uri.rfind("sim:", 0) != 0) {
    p.push_back({"mode.generate_template_from_sim", "only with a sim: camera"});
  }
}

void validate_links_and_rates(const PayloadConfig& c, FieldErrors& p) {
  check_endpoint(p, "links.downlink", c.links.downlink, false);
  check_endpoint(p, "links.uplink", c.links.uplink, true);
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
  check_range(p, "frame_buffer.keep_s", c.frame_buffer.keep_s, 0.1, 3600);
  check_range(p, "frame_buffer.recent_s", c.frame_buffer.recent_s, 0, 60);
  check_range(p, "frame_buffer.max_mib", c.frame_buffer.max_mib, 1, 65536);
  check_range(p, "frame_buffer.max_target_speed_px_s", c.frame_buffer.max_target_speed_px_s, 0, 10000);
  check_range(p, "frame_buffer.min_window_px", c.frame_buffer.min_window_px, 0, 4096);
  check_stats_interval(p, "stats.print_interval_s", c.stats.print_interval_s, 3600);
}

void validate_gimbal_role(const PayloadConfig& c, FieldErrors& p) {
  check_range(p, "gimbal.manager.system", c.gimbal_role.manager_system, 0, 254);
  check_range(p, "gimbal.manager.component", c.gimbal_role.manager_component, 1, 254);
  if (c.gimbal_role.role == GimbalRole::device && c.gimbal_role.manager_component == c.gimbal_component &&
      (c.gimbal_role.manager_system == 0 || c.gimbal_role.manager_system == c.system_id)) {
    p.push_back({"gimbal.manager.component", "is the gimbal itself: the manager is another component"});
  }
}

}  // namespace

FieldErrors PayloadConfig::validate() const {
  FieldErrors p;
  validate_identity_camera_mode(*this, p);
  validate_links_and_rates(*this, p);
  validate_gimbal_role(*this, p);
  append_prefixed(p, "gimbal", gimbal.validate());
  append_prefixed(p, "gimbal.control", control.validate());
  append_prefixed(p, "tracker", tracker.params.validate());
  append_prefixed(p, "video", video.validate());
  return p;
}

expected<PayloadConfig, config::ConfigErrors> parse_config(const std::string& yaml_text, const std::string& origin) {
  auto reader = config::Reader::from_string(yaml_text, origin);
  if (!reader) return unexpected(config::ConfigErrors{reader.error()});
  PayloadConfig c;
  c.source = origin;
  read_config(reader->root(), c);
  return reader->finish(std::move(c));
}

expected<PayloadConfig, config::ConfigErrors> load_config(const std::filesystem::path& file) {
  auto reader = config::Reader::from_file(file);
  if (!reader) return unexpected(config::ConfigErrors{reader.error()});
  PayloadConfig c;
  c.source = file;
  read_config(reader->root(), c);
  return reader->finish(std::move(c));
}

}  // namespace skytrack::payload
