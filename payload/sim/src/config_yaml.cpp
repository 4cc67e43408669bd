// YAML → SimConfig through the one config reader (skytrack/shared/config.hpp): a wrong type, an
// unknown key or a value validate() refuses is reported by file, line and dotted name.
#include <skytrack/shared/config.hpp>
#include <skytrack/sim/config.hpp>
#include <string>

namespace skytrack::sim {
namespace {

using config::Node;

[[nodiscard]] std::string resolve(const std::string& path, const std::filesystem::path& base) {
  if (path.empty() || std::filesystem::path{path}.is_absolute()) return path;
  return (base / path).lexically_normal().string();
}

// A list under `key`: cleared when present (the file replaces the default list), each element passed on.
template <class T, class F>
void read_list(const Node& parent, const char* key, std::vector<T>& out, F&& per_item) {
  const Node list = parent.child(key);
  if (!list.present()) return;
  if (!list.is_sequence()) {
    list.error("must be a list");
    return;
  }
  out.clear();
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Node item = list.at(i);
    T value{};
    if (item.expect_map()) per_item(item, value);
    out.push_back(value);
  }
}

void read_window(const Node& n, Window& w) {
  if (!n.expect_map()) return;
  n.read("start_s", w.start_s);
  n.read("duration_s", w.duration_s);
}

void read_path(const Node& n, PathConfig& p) {
  if (!n.expect_map()) return;
  (void)n.read_choice("kind", p.kind, kPathKindNames);
  n.read("centre_x_m", p.centre_x_m);
  n.read("centre_y_m", p.centre_y_m);
  n.read("radius_x_m", p.radius_x_m);
  n.read("radius_y_m", p.radius_y_m);
  n.read("speed_mps", p.speed_mps);
  n.read("speed_variation", p.speed_variation);
  n.read("clockwise", p.clockwise);
  read_list(n, "waypoints", p.waypoints, [](const Node& item, Waypoint& w) {
    item.read("x_m", w.x_m);
    item.read("y_m", w.y_m);
    item.read("speed_mps", w.speed_mps);
  });
}

void read_effects(const Node& n, EffectsConfig& e) {
  if (!n.expect_map()) return;
  if (const Node il = n.child("illumination"); il.expect_map()) {
    il.read("gain_amplitude", e.illumination.gain_amplitude);
    il.read("offset_amplitude", e.illumination.offset_amplitude);
    il.read("period_s", e.illumination.period_s);
  }
  if (const Node v = n.child("vibration"); v.expect_map()) {
    read_list(v, "bursts", e.vibration.bursts, [](const Node& item, Window& w) { read_window(item, w); });
    v.read("random_bursts_per_min", e.vibration.random_bursts_per_min);
    v.read("random_burst_duration_s", e.vibration.random_burst_duration_s);
    v.read("kernel_length_px", e.vibration.kernel_length_px);
  }
  n.read("noise_sigma", e.noise_sigma);
  n.read("drop_probability", e.drop_probability);
  read_list(n, "occluders", e.occluders, [](const Node& item, OccluderConfig& o) {
    read_window(item.child("window"), o.window);
    item.read("radius_m", o.radius_m);
  });
}

void read_decoy(const Node& n, DecoyConfig& d) {
  n.read("follow_path", d.follow_path);
  n.read("lag_s", d.lag_s);
  n.read("x_m", d.x_m);
  n.read("y_m", d.y_m);
  n.read("heading_deg", d.heading_deg);
  const Node tint = n.child("tint_bgr");
  if (!tint.present()) return;
  if (!tint.is_sequence() || tint.size() != 3) {
    tint.error("must be a list of 3 gains");
    return;
  }
  for (std::size_t i = 0; i < 3; ++i) {
    if (!tint.at(i).read_self(d.tint_bgr[i])) return;
  }
}

void read_config(Node root, const std::filesystem::path& base, SimConfig& c) {
  root.read("seed", c.seed);
  if (const Node r = root.child("camera"); r.expect_map()) {
    r.read("width_px", c.camera.width_px);
    r.read("height_px", c.camera.height_px);
    r.read("hfov_deg", c.camera.hfov_deg);
    r.read("fps", c.camera.fps);
  }
  if (const Node r = root.child("aircraft"); r.expect_map()) {
    r.read("altitude_m", c.aircraft.altitude_m);
    r.read("x_m", c.aircraft.x_m);
    r.read("y_m", c.aircraft.y_m);
    r.read("vx_mps", c.aircraft.vx_mps);
    r.read("vy_mps", c.aircraft.vy_mps);
  }
  if (const Node r = root.child("ground"); r.expect_map()) {
    if (r.read("image", c.ground.image)) c.ground.image = resolve(c.ground.image, base);
    r.read("metres_per_pixel", c.ground.metres_per_pixel);
    r.read("tile", c.ground.tile);
    r.read("procedural_size_px", c.ground.procedural_size_px);
  }
  if (const Node r = root.child("target"); r.expect_map()) {
    if (r.read("image", c.target.image)) c.target.image = resolve(c.target.image, base);
    r.read("length_m", c.target.length_m);
    read_path(r.child("path"), c.target.path);
  }
  read_list(root, "decoys", c.decoys, [](const Node& item, DecoyConfig& d) { read_decoy(item, d); });
  read_effects(root.child("effects"), c.effects);
}

expected<SimConfig, config::ConfigErrors> read(expected<config::Reader, config::ConfigError> reader,
                                               const std::filesystem::path& base_dir) {
  if (!reader) return unexpected(config::ConfigErrors{reader.error()});
  SimConfig c = default_sim_config();
  read_config(reader->root(), base_dir, c);
  return reader->finish(std::move(c));
}

}  // namespace

expected<SimConfig, config::ConfigErrors> parse_sim_config(std::string_view yaml_text,
                                                           const std::filesystem::path& base_dir,
                                                           const std::string& origin) {
  return read(config::Reader::from_string(std::string{yaml_text}, origin), base_dir);
}

expected<SimConfig, config::ConfigErrors> load_sim_config(const std::filesystem::path& file) {
  return read(config::Reader::from_file(file), file.parent_path());
}

}  // namespace skytrack::sim
