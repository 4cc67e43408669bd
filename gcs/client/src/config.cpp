// config/gcs.yaml → GcsConfig through the one config reader (skytrack/shared/config.hpp).
#include "skytrack/gcs/client/config.hpp"

#include <charconv>

#include <fmt/format.h>

#include "skytrack/gcs/client/uplink_budget.hpp"

#include "skytrack/shared/endpoint.hpp"

namespace skytrack::gcs {

namespace {

using config::Node;

void read_axis(const Node& n, AxisShaping& a) {
  if (!n.expect_map()) return;
  n.read("axis", a.index);
  n.read("deadband", a.deadband);
  n.read("expo", a.expo);
  n.read("invert", a.inverted);
}

// buttons: {0: track, 1: stop}: keys are SDL button numbers, values actions.
void read_buttons(const Node& n, std::map<int, ButtonAction>& buttons) {
  if (!n.present()) return;
  if (!n.is_map()) {
    n.error("expected a map of button: action");
    return;
  }
  buttons.clear();
  for (const auto& key : n.keys()) {
    int button = -1;
    const auto [end, ec] = std::from_chars(key.data(), key.data() + key.size(), button);
    std::string name;
    if (!n.read(key, name)) continue;
    if (ec != std::errc{} || end != key.data() + key.size()) {
      n.error(key, "'" + key + "' is not a button number");
    } else if (const auto action = button_action_from_string(name)) {
      buttons[button] = *action;
    } else {
      n.error(key, "unknown action '" + name + "' (track, stop, centre, select)");
    }
  }
}

void read_joystick(const Node& js, JoystickConfig& j) {
  if (!js.expect_map()) return;
  js.read("enabled", j.enabled);
  js.read("device", j.device);
  js.read("stream_rate_hz", j.stream_rate_hz);
  js.read("keepalive_ms", j.keepalive_ms);
  js.read("min_change", j.min_change);
  read_axis(js.child("yaw"), j.yaw);
  read_axis(js.child("pitch"), j.pitch);
  read_buttons(js.child("buttons"), j.buttons);
}

void read_console(const Node& con, ConsoleSection& c) {
  if (!con.expect_map()) return;
  con.read("select_box_px", c.select_box_px);
  con.read("jog_rate", c.jog_rate);
  con.read("jog_hold_ms", c.jog_hold_ms);
  if (std::string mode; con.read("graphics", mode)) {
    if (const auto g = console_graphics_from_string(mode)) {
      c.graphics = *g;
    } else {
      con.error("graphics", "unknown mode '" + mode + "' (auto, symbols, sixel)");
    }
  }
}

void read_video(const Node& video, VideoSection& v) {
  if (!video.expect_map()) return;
  if (std::string source; video.read("source", source)) {
    if (auto parsed = parse_video_source(source)) {
      v.source = *parsed;
    } else {
      video.error("source", parsed.error());
    }
  }
  video.read("listen_address", v.listen_address);
  video.read("accept_from", v.accept_from);
  video.read("stale_ms", v.stale_ms);
  video.read("max_width_px", v.max_width_px);
  video.read("max_height_px", v.max_height_px);
}

// Relative paths in the file are relative to the file's folder.
void read_path_from(const Node& n, std::string_view key, std::string& out, const std::filesystem::path& base) {
  if (n.read(key, out) && !out.empty() && std::filesystem::path{out}.is_relative()) out = (base / out).string();
}

void read_config(Node root, const std::filesystem::path& base_dir, GcsConfig& c) {
  if (const Node id = root.child("identity"); id.expect_map()) {
    id.read("system_id", c.identity.system_id);
    id.read("component_id", c.identity.component_id);
    id.read("payload_system", c.identity.payload_system);
    id.read("camera_component", c.identity.camera_component);
    id.read("gimbal_component", c.identity.gimbal_component);
  }
  if (const Node links = root.child("links"); links.expect_map()) {
    links.read("downlink", c.links.downlink);
    links.read("uplink", c.links.uplink);
    links.read("uplink_bits_per_second", c.links.uplink_bits_per_second);
  }
  if (const Node b = root.child("uplink_budget"); b.expect_map()) {
    b.read("bits_per_byte", c.uplink_budget.bits_per_byte);
    b.read("max_queue_s", c.uplink_budget.max_queue_s);
    if (const Node shares = b.child("shares"); shares.expect_map()) {
      shares.read("selection", c.uplink_budget.selection_share);
      shares.read("joystick", c.uplink_budget.joystick_share);
      shares.read("rest", c.uplink_budget.rest_share);
    }
  }
  if (const Node signing = root.child("signing"); signing.expect_map()) {
    read_path_from(signing, "key_file", c.signing.key_file, base_dir);
    signing.read("sign_uplink", c.signing.sign_uplink);
    signing.read("downlink_require_signed", c.signing.downlink_require_signed);
    read_path_from(signing, "state_file", c.signing.state_file, base_dir);
  }
  if (const Node cmd = root.child("commands"); cmd.expect_map()) {
    cmd.read("ack_timeout_ms", c.commands.ack_timeout_ms);
    cmd.read("default_timeout_s", c.commands.default_timeout_s);
  }
  root.read("discovery_interval_ms", c.discovery_interval_ms);
  if (const Node session = root.child("session"); session.expect_map()) {
    session.read("root", c.session.root);
    session.read("write_frames", c.session.write_frames);
    session.read("write_overlays", c.session.write_overlays);
  }
  read_joystick(root.child("joystick"), c.joystick);
  read_console(root.child("console"), c.console);
  read_video(root.child("video"), c.video);
}

void check_id(FieldErrors& out, const char* field, std::uint8_t v) {
  if (v < 1) out.push_back({std::string{"identity."} + field, "must be in [1, 255], got 0"});
}

// The budget's fields, and what they imply together with the rate: a keepalive the joystick's share
// can carry. (The payload's watchdog is not known here; the message names it.)
void validate_budget(const GcsConfig& c, FieldErrors& out) {
  const auto& b = c.uplink_budget;
  if (b.bits_per_byte < 8 || b.bits_per_byte > 12) out.push_back({"uplink_budget.bits_per_byte", "not in [8, 12]"});
  if (!(b.max_queue_s >= 0.05 && b.max_queue_s <= 10)) out.push_back({"uplink_budget.max_queue_s", "not in [0.05, 10]"});
  const std::pair<const char*, double> shares[] = {
      {"selection", b.selection_share}, {"joystick", b.joystick_share}, {"rest", b.rest_share}};
  double sum = 0;
  for (const auto& [name, v] : shares) {
    if (!(v >= 0 && v <= 1)) out.push_back({std::string{"uplink_budget.shares."} + name, "not in [0, 1]"});
    sum += v;
  }
  if (sum > 1.0 + 1e-9) out.push_back({"uplink_budget.shares", fmt::format("add up to {:.2f}, more than the whole rate", sum)});
  if (!out.empty() || !(c.links.uplink_bits_per_second >= 300) || !(b.joystick_share > 0)) return;
  const UplinkBudget budget{c.links, b, true};
  const auto interval = std::chrono::duration<double, std::milli>(budget.setpoint_interval(c.joystick.stream_rate_hz));
  if (c.joystick.keepalive_ms < interval.count()) {
    out.push_back({"joystick.keepalive_ms",
                   fmt::format("{} ms is shorter than the {:.0f} ms between two setpoints that the joystick's share "
                               "({:.0f} % of {:.0f} bit/s) carries: raise it, and the payload's "
                               "watchdogs.setpoint_timeout_ms above it",
                               c.joystick.keepalive_ms, interval.count(), 100 * b.joystick_share,
                               c.links.uplink_bits_per_second)});
  }
}

expected<GcsConfig, config::ConfigErrors> read(expected<config::Reader, config::ConfigError> reader,
                                               const std::filesystem::path& base_dir) {
  if (!reader) return unexpected(config::ConfigErrors{reader.error()});
  GcsConfig c;
  read_config(reader->root(), base_dir, c);
  return reader->finish(std::move(c));
}

}  // namespace

std::string_view to_string(ConsoleGraphics g) { return name_of(kConsoleGraphicsNames, g); }

std::optional<ConsoleGraphics> console_graphics_from_string(std::string_view s) {
  return value_of(kConsoleGraphicsNames, s);
}

expected<VideoSource, std::string> parse_video_source(std::string_view t) {
  VideoSource s;
  if (t == "auto") return s;
  if (t == "off") {
    s.kind = VideoSourceKind::off;
    return s;
  }
  if (t.starts_with("udp:")) {
    const auto p = t.substr(4);
    int port = 0;
    const auto [end, ec] = std::from_chars(p.data(), p.data() + p.size(), port);
    if (ec != std::errc{} || end != p.data() + p.size() || port < 1 || port > 65535) {
      return unexpected("video source '" + std::string{t} + "': want udp:PORT with PORT in 1..65535");
    }
    s.kind = VideoSourceKind::udp;
    s.udp_port = port;
    return s;
  }
  if (t.starts_with("rtsp://")) {
    if (!plausible_rtsp_url(t)) {
      return unexpected("video source '" + std::string{t} +
                        "': not a usable rtsp:// URL (at most 159 characters, no spaces, quotes or '!')");
    }
    s.kind = VideoSourceKind::rtsp;
    s.rtsp_url = std::string{t};
    return s;
  }
  return unexpected("video source '" + std::string{t} + "': want auto, off, udp:PORT or rtsp://HOST:PORT/PATH");
}

std::string to_string(const VideoSource& s) {
  switch (s.kind) {
    case VideoSourceKind::automatic: return "auto";
    case VideoSourceKind::off: return "off";
    case VideoSourceKind::udp: return "udp:" + std::to_string(s.udp_port);
    case VideoSourceKind::rtsp: return s.rtsp_url;
  }
  return "?";
}

bool plausible_rtsp_url(std::string_view url) {
  constexpr std::string_view allowed =
      "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-._~:/?#[]@&=+%,;";
  return url.starts_with("rtsp://") && url.size() > 7 && url.size() <= 159 &&
         url.find_first_not_of(allowed) == std::string_view::npos;
}

FieldErrors GcsConfig::validate() const {
  FieldErrors out;
  check_id(out, "system_id", identity.system_id);
  check_id(out, "component_id", identity.component_id);
  check_id(out, "payload_system", identity.payload_system);
  check_id(out, "camera_component", identity.camera_component);
  check_id(out, "gimbal_component", identity.gimbal_component);
  if (auto r = link::parse_endpoint(links.downlink); !r) out.push_back({"links.downlink", r.error().message});
  if (auto r = link::parse_endpoint(links.uplink); !r) out.push_back({"links.uplink", r.error().message});
  if (!(links.uplink_bits_per_second >= 300)) out.push_back({"links.uplink_bits_per_second", "must be >= 300"});
  if (commands.ack_timeout_ms < 10 || commands.ack_timeout_ms > 120000) {
    out.push_back({"commands.ack_timeout_ms", "not in [10, 120000]"});
  }
  if (!(commands.default_timeout_s > 0)) out.push_back({"commands.default_timeout_s", "must be > 0"});
  if (discovery_interval_ms < 50) out.push_back({"discovery_interval_ms", "must be >= 50"});
  if (console.select_box_px < 4) out.push_back({"console.select_box_px", "must be >= 4"});
  if (!(console.jog_rate >= 0 && console.jog_rate <= 1)) out.push_back({"console.jog_rate", "not in [0, 1]"});
  if (console.jog_hold_ms < 20) out.push_back({"console.jog_hold_ms", "must be >= 20"});
  if (video.listen_address.empty() || video.listen_address.find_first_not_of("0123456789.") != std::string::npos) {
    out.push_back({"video.listen_address", "'" + video.listen_address + "' is not an IPv4 address"});
  }
  if (video.accept_from.find_first_not_of("0123456789.") != std::string::npos) {
    out.push_back({"video.accept_from", "'" + video.accept_from + "' is not an IPv4 address"});
  }
  if (video.stale_ms < 200 || video.stale_ms > 60000) out.push_back({"video.stale_ms", "not in [200, 60000]"});
  if (video.max_width_px < 16 || video.max_width_px > 16384) out.push_back({"video.max_width_px", "not in [16, 16384]"});
  if (video.max_height_px < 16 || video.max_height_px > 16384) {
    out.push_back({"video.max_height_px", "not in [16, 16384]"});
  }
  append_prefixed(out, "joystick", joystick.validate());
  validate_budget(*this, out);
  return out;
}

expected<GcsConfig, config::ConfigErrors> parse_gcs_config(const std::string& text, const std::filesystem::path& base_dir,
                                                           const std::string& origin) {
  return read(config::Reader::from_string(text, origin), base_dir);
}

expected<GcsConfig, config::ConfigErrors> load_gcs_config(const std::filesystem::path& file) {
  return read(config::Reader::from_file(file), file.parent_path());
}

}  // namespace skytrack::gcs
