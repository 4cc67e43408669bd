// config/gcs.yaml → GcsConfig. yaml-cpp throws; start-up only, every exception becomes an error value.
#include "skytrack/gcs/client/config.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <set>
#include <sstream>

#include "skytrack/shared/endpoint.hpp"

namespace skytrack::gcs {

namespace {

struct Bad {
  int line;
  std::string message;
};

int line_of(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

void known_keys(const YAML::Node& map, const std::string& where, std::set<std::string> keys) {
  if (!map) return;
  if (!map.IsMap()) throw Bad{line_of(map), where + ": expected a map"};
  for (const auto& kv : map) {
    if (!keys.contains(kv.first.Scalar())) {
      throw Bad{line_of(kv.first), where + ": unknown key '" + kv.first.Scalar() + "'"};
    }
  }
}

template <class T>
void read(const YAML::Node& map, const char* key, T& out, const std::string& where) {
  if (!map || !map[key]) return;
  try {
    out = map[key].as<T>();
  } catch (const YAML::Exception&) {
    throw Bad{line_of(map[key]), where + "." + key + ": wrong type ('" + map[key].Scalar() + "')"};
  }
}

void read_id(const YAML::Node& map, const char* key, std::uint8_t& out) {
  int v = out;
  read(map, key, v, "identity");
  if (v < 1 || v > 255) throw Bad{line_of(map[key]), std::string{"identity."} + key + ": not in [1, 255]"};
  out = static_cast<std::uint8_t>(v);
}

void read_axis(const YAML::Node& n, AxisShaping& a, const std::string& where) {
  known_keys(n, where, {"axis", "deadband", "expo", "invert"});
  read(n, "axis", a.index, where);
  read(n, "deadband", a.deadband, where);
  read(n, "expo", a.expo, where);
  read(n, "invert", a.inverted, where);
}

}  // namespace

std::string_view to_string(ConsoleGraphics g) {
  switch (g) {
    case ConsoleGraphics::auto_detect: return "auto";
    case ConsoleGraphics::symbols: return "symbols";
    case ConsoleGraphics::sixel: return "sixel";
  }
  return "?";
}

std::optional<ConsoleGraphics> console_graphics_from_string(std::string_view s) {
  for (auto g : {ConsoleGraphics::auto_detect, ConsoleGraphics::symbols, ConsoleGraphics::sixel}) {
    if (s == to_string(g)) return g;
  }
  return std::nullopt;
}

expected<void, std::string> GcsConfig::validate() const {
  if (auto r = link::parse_endpoint(links.downlink); !r) return unexpected("links.downlink: " + r.error().message);
  if (auto r = link::parse_endpoint(links.uplink); !r) return unexpected("links.uplink: " + r.error().message);
  if (!(links.uplink_bits_per_second >= 300)) return unexpected(std::string{"links.uplink_bits_per_second: < 300"});
  if (commands.ack_timeout_ms < 10 || commands.ack_timeout_ms > 120000) {
    return unexpected(std::string{"commands.ack_timeout_ms: not in [10, 120000]"});
  }
  if (!(commands.default_timeout_s > 0)) return unexpected(std::string{"commands.default_timeout_s: must be > 0"});
  if (discovery_interval_ms < 50) return unexpected(std::string{"discovery_interval_ms: < 50"});
  if (console.select_box_px < 4) return unexpected(std::string{"console.select_box_px: < 4"});
  if (!(console.jog_rate >= 0 && console.jog_rate <= 1)) return unexpected(std::string{"console.jog_rate: not in [0, 1]"});
  if (console.jog_hold_ms < 20) return unexpected(std::string{"console.jog_hold_ms: < 20"});
  return joystick.validate();
}

expected<GcsConfig, std::string> parse_gcs_config(const std::string& text, const std::filesystem::path& base_dir) {
  GcsConfig c;
  try {
    const YAML::Node root = YAML::Load(text);
    if (root.IsNull()) return c;
    known_keys(root, "gcs.yaml", {"identity", "links", "signing", "commands", "discovery_interval_ms", "session",
                                  "joystick", "console"});
    const auto id = root["identity"];
    known_keys(id, "identity", {"system_id", "component_id", "payload_system", "camera_component", "gimbal_component"});
    read_id(id, "system_id", c.identity.system_id);
    read_id(id, "component_id", c.identity.component_id);
    read_id(id, "payload_system", c.identity.payload_system);
    read_id(id, "camera_component", c.identity.camera_component);
    read_id(id, "gimbal_component", c.identity.gimbal_component);
    const auto links = root["links"];
    known_keys(links, "links", {"downlink", "uplink", "uplink_bits_per_second"});
    read(links, "downlink", c.links.downlink, "links");
    read(links, "uplink", c.links.uplink, "links");
    read(links, "uplink_bits_per_second", c.links.uplink_bits_per_second, "links");
    const auto signing = root["signing"];
    known_keys(signing, "signing", {"key_file", "sign_uplink", "downlink_require_signed", "state_file"});
    read(signing, "key_file", c.signing.key_file, "signing");
    read(signing, "sign_uplink", c.signing.sign_uplink, "signing");
    read(signing, "downlink_require_signed", c.signing.downlink_require_signed, "signing");
    read(signing, "state_file", c.signing.state_file, "signing");
    if (!c.signing.state_file.empty() && std::filesystem::path{c.signing.state_file}.is_relative()) {
      c.signing.state_file = (base_dir / c.signing.state_file).string();
    }
    if (!c.signing.key_file.empty() && std::filesystem::path{c.signing.key_file}.is_relative()) {
      c.signing.key_file = (base_dir / c.signing.key_file).string();
    }
    const auto cmd = root["commands"];
    known_keys(cmd, "commands", {"ack_timeout_ms", "default_timeout_s"});
    read(cmd, "ack_timeout_ms", c.commands.ack_timeout_ms, "commands");
    read(cmd, "default_timeout_s", c.commands.default_timeout_s, "commands");
    read(root, "discovery_interval_ms", c.discovery_interval_ms, "gcs.yaml");
    const auto session = root["session"];
    known_keys(session, "session", {"root", "write_frames", "write_overlays"});
    std::string session_root = c.session.root.string();
    read(session, "root", session_root, "session");
    c.session.root = std::filesystem::path{session_root};
    read(session, "write_frames", c.session.write_frames, "session");
    read(session, "write_overlays", c.session.write_overlays, "session");
    const auto js = root["joystick"];
    known_keys(js, "joystick", {"enabled", "device", "stream_rate_hz", "yaw", "pitch", "buttons"});
    read(js, "enabled", c.joystick.enabled, "joystick");
    read(js, "device", c.joystick.device, "joystick");
    read(js, "stream_rate_hz", c.joystick.stream_rate_hz, "joystick");
    if (js) {
      read_axis(js["yaw"], c.joystick.yaw, "joystick.yaw");
      read_axis(js["pitch"], c.joystick.pitch, "joystick.pitch");
      if (const auto b = js["buttons"]) {
        if (!b.IsMap()) throw Bad{line_of(b), "joystick.buttons: expected a map of button: action"};
        c.joystick.buttons.clear();
        for (const auto& kv : b) {
          int button = -1;
          if (!YAML::convert<int>::decode(kv.first, button)) {
            throw Bad{line_of(kv.first), "joystick.buttons: '" + kv.first.Scalar() + "' is not a button number"};
          }
          auto action = button_action_from_string(kv.second.Scalar());
          if (!action) {
            throw Bad{line_of(kv.second),
                      "joystick.buttons: unknown action '" + kv.second.Scalar() + "' (track, stop, centre, select)"};
          }
          c.joystick.buttons[button] = *action;
        }
      }
    }
    const auto con = root["console"];
    known_keys(con, "console", {"select_box_px", "jog_rate", "jog_hold_ms", "graphics"});
    read(con, "select_box_px", c.console.select_box_px, "console");
    read(con, "jog_rate", c.console.jog_rate, "console");
    read(con, "jog_hold_ms", c.console.jog_hold_ms, "console");
    if (con && con["graphics"]) {
      const auto g = console_graphics_from_string(con["graphics"].Scalar());
      if (!g) {
        throw Bad{line_of(con["graphics"]),
                  "console.graphics: unknown mode '" + con["graphics"].Scalar() + "' (auto, symbols, sixel)"};
      }
      c.console.graphics = *g;
    }
  } catch (const Bad& b) {
    return unexpected("line " + std::to_string(b.line) + ": " + b.message);
  } catch (const YAML::Exception& e) {
    return unexpected("line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (auto v = c.validate(); !v) return unexpected(v.error());
  return c;
}

expected<GcsConfig, std::string> load_gcs_config(const std::filesystem::path& file) {
  std::ifstream in{file};
  if (!in) return unexpected(file.string() + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  auto r = parse_gcs_config(ss.str(), file.parent_path());
  if (!r) return unexpected(file.string() + ": " + r.error());
  return r;
}

}  // namespace skytrack::gcs
