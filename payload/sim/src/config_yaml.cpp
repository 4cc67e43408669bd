// YAML → SimConfig. Every key is checked: a wrong type or an unknown key is refused by its dotted
// name. Start-up code, so exceptions are used inside and turned into an error value at the edge.
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <set>
#include <skytrack/sim/config.hpp>
#include <sstream>
#include <string>

namespace skytrack::sim {
namespace {

struct FieldError {
  std::string field;
  std::string reason;
};

// Reads the keys of one YAML map, remembering which were used so unknown ones can be named.
class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string prefix) : node_{node}, prefix_{std::move(prefix)} {
    if (node_ && !node_.IsNull() && !node_.IsMap()) throw FieldError{name(""), "must be a map"};
  }

  template <class T>
  void get(const char* key, T& out) {
    const YAML::Node v = take(key);
    if (!v || v.IsNull()) return;
    if (!v.IsScalar()) throw FieldError{name(key), "must be a single value"};
    try {
      out = v.as<T>();
    } catch (const YAML::Exception&) {
      throw FieldError{name(key), "cannot read '" + v.Scalar() + "' as " + type_name<T>()};
    }
  }

  [[nodiscard]] YAML::Node child(const char* key) { return take(key); }
  [[nodiscard]] std::string name(std::string_view key) const {
    if (key.empty()) return prefix_.empty() ? "(top level)" : prefix_;
    return prefix_.empty() ? std::string{key} : prefix_ + "." + std::string{key};
  }

  // Throws naming the first key that no get()/child() asked for.
  void finish() const {
    if (!node_ || !node_.IsMap()) return;
    for (const auto& kv : node_) {
      const auto key = kv.first.as<std::string>();
      if (!used_.contains(key)) throw FieldError{name(key), "unknown key"};
    }
  }

 private:
  [[nodiscard]] YAML::Node take(const char* key) {
    used_.insert(key);
    if (!node_ || !node_.IsMap()) return YAML::Node{};
    return node_[key];
  }
  template <class T>
  [[nodiscard]] static const char* type_name() {
    if constexpr (std::is_same_v<T, bool>)
      return "true/false";
    else if constexpr (std::is_integral_v<T>)
      return "an integer";
    else if constexpr (std::is_floating_point_v<T>)
      return "a number";
    else
      return "text";
  }

  YAML::Node node_;
  std::string prefix_;
  std::set<std::string> used_;
};

[[nodiscard]] std::string resolve(const std::string& path, const std::filesystem::path& base) {
  if (path.empty() || std::filesystem::path{path}.is_absolute()) return path;
  return (base / path).lexically_normal().string();
}

template <class F>
void read_list(MapReader& parent, const char* key, F&& per_item) {
  const YAML::Node list = parent.child(key);
  if (!list || list.IsNull()) return;
  if (!list.IsSequence()) throw FieldError{parent.name(key), "must be a list"};
  for (std::size_t i = 0; i < list.size(); ++i) {
    per_item(list[i], parent.name(key) + "[" + std::to_string(i) + "]");
  }
}

void read_window(const YAML::Node& n, const std::string& prefix, Window& w) {
  MapReader r{n, prefix};
  r.get("start_s", w.start_s);
  r.get("duration_s", w.duration_s);
  r.finish();
}

void read_path(const YAML::Node& n, PathConfig& p) {
  MapReader r{n, "target.path"};
  std::string kind{to_string(p.kind)};
  r.get("kind", kind);
  if (kind == "ellipse")
    p.kind = PathKind::ellipse;
  else if (kind == "waypoints")
    p.kind = PathKind::waypoints;
  else
    throw FieldError{"target.path.kind", "must be ellipse or waypoints, got '" + kind + "'"};
  r.get("centre_x_m", p.centre_x_m);
  r.get("centre_y_m", p.centre_y_m);
  r.get("radius_x_m", p.radius_x_m);
  r.get("radius_y_m", p.radius_y_m);
  r.get("speed_mps", p.speed_mps);
  r.get("speed_variation", p.speed_variation);
  r.get("clockwise", p.clockwise);
  if (r.child("waypoints")) p.waypoints.clear();
  read_list(r, "waypoints", [&](const YAML::Node& item, const std::string& prefix) {
    Waypoint w;
    MapReader wr{item, prefix};
    wr.get("x_m", w.x_m);
    wr.get("y_m", w.y_m);
    wr.get("speed_mps", w.speed_mps);
    wr.finish();
    p.waypoints.push_back(w);
  });
  r.finish();
}

void read_effects(const YAML::Node& n, EffectsConfig& e) {
  MapReader r{n, "effects"};
  {
    MapReader il{r.child("illumination"), "effects.illumination"};
    il.get("gain_amplitude", e.illumination.gain_amplitude);
    il.get("offset_amplitude", e.illumination.offset_amplitude);
    il.get("period_s", e.illumination.period_s);
    il.finish();
  }
  {
    MapReader vr{r.child("vibration"), "effects.vibration"};
    if (vr.child("bursts")) e.vibration.bursts.clear();
    read_list(vr, "bursts", [&](const YAML::Node& item, const std::string& prefix) {
      Window w;
      read_window(item, prefix, w);
      e.vibration.bursts.push_back(w);
    });
    vr.get("random_bursts_per_min", e.vibration.random_bursts_per_min);
    vr.get("random_burst_duration_s", e.vibration.random_burst_duration_s);
    vr.get("kernel_length_px", e.vibration.kernel_length_px);
    vr.finish();
  }
  r.get("noise_sigma", e.noise_sigma);
  r.get("drop_probability", e.drop_probability);
  if (r.child("occluders")) e.occluders.clear();
  read_list(r, "occluders", [&](const YAML::Node& item, const std::string& prefix) {
    OccluderConfig o;
    MapReader orr{item, prefix};
    read_window(orr.child("window"), prefix + ".window", o.window);
    orr.get("radius_m", o.radius_m);
    orr.finish();
    e.occluders.push_back(o);
  });
  r.finish();
}

void read_decoy(const YAML::Node& n, const std::string& prefix, DecoyConfig& d) {
  MapReader r{n, prefix};
  r.get("follow_path", d.follow_path);
  r.get("lag_s", d.lag_s);
  r.get("x_m", d.x_m);
  r.get("y_m", d.y_m);
  r.get("heading_deg", d.heading_deg);
  const YAML::Node tint = r.child("tint_bgr");
  if (tint && !tint.IsNull()) {
    if (!tint.IsSequence() || tint.size() != 3)
      throw FieldError{prefix + ".tint_bgr", "must be a list of 3 gains"};
    for (std::size_t i = 0; i < 3; ++i) {
      try {
        d.tint_bgr[i] = tint[i].as<double>();
      } catch (const YAML::Exception&) {
        throw FieldError{prefix + ".tint_bgr", "must be a list of 3 numbers"};
      }
    }
  }
  r.finish();
}

SimConfig read_config(const YAML::Node& root, const std::filesystem::path& base) {
  SimConfig c = default_sim_config();
  MapReader top{root, ""};
  top.get("seed", c.seed);
  {
    MapReader r{top.child("camera"), "camera"};
    r.get("width_px", c.camera.width_px);
    r.get("height_px", c.camera.height_px);
    r.get("hfov_deg", c.camera.hfov_deg);
    r.get("fps", c.camera.fps);
    r.finish();
  }
  {
    MapReader r{top.child("aircraft"), "aircraft"};
    r.get("altitude_m", c.aircraft.altitude_m);
    r.get("x_m", c.aircraft.x_m);
    r.get("y_m", c.aircraft.y_m);
    r.get("vx_mps", c.aircraft.vx_mps);
    r.get("vy_mps", c.aircraft.vy_mps);
    r.finish();
  }
  {
    MapReader r{top.child("ground"), "ground"};
    r.get("image", c.ground.image);
    c.ground.image = resolve(c.ground.image, base);
    r.get("metres_per_pixel", c.ground.metres_per_pixel);
    r.get("tile", c.ground.tile);
    r.get("procedural_size_px", c.ground.procedural_size_px);
    r.finish();
  }
  {
    MapReader r{top.child("target"), "target"};
    r.get("image", c.target.image);
    c.target.image = resolve(c.target.image, base);
    r.get("length_m", c.target.length_m);
    read_path(r.child("path"), c.target.path);
    r.finish();
  }
  if (top.child("decoys")) c.decoys.clear();
  read_list(top, "decoys", [&](const YAML::Node& item, const std::string& prefix) {
    DecoyConfig d;
    read_decoy(item, prefix, d);
    c.decoys.push_back(d);
  });
  read_effects(top.child("effects"), c.effects);
  top.finish();
  return c;
}

}  // namespace

expected<SimConfig, SimConfigError> parse_sim_config(std::string_view yaml_text,
                                                     const std::filesystem::path& base_dir) {
  try {
    const YAML::Node root = YAML::Load(std::string{yaml_text});
    SimConfig c = read_config(root, base_dir);
    if (auto v = c.validate(); !v) return unexpected(v.error());
    return c;
  } catch (const FieldError& e) {
    return unexpected(SimConfigError{e.field, e.reason});
  } catch (const YAML::Exception& e) {
    return unexpected(SimConfigError{"(yaml)", e.what()});
  }
}

expected<SimConfig, SimConfigError> load_sim_config(const std::filesystem::path& file) {
  std::ifstream in{file};
  if (!in) return unexpected(SimConfigError{"(file)", "cannot read " + file.string()});
  std::ostringstream text;
  text << in.rdbuf();
  auto c = parse_sim_config(text.str(), file.parent_path());
  if (!c)
    return unexpected(SimConfigError{c.error().field, c.error().reason + " (in " + file.string() + ")"});
  return c;
}

}  // namespace skytrack::sim
