#pragma once
// The whole system on 127.0.0.1 for the end-to-end tests: the real skytrack-payload on the simulated
// world, skytrack-link processes as the slow uplink (and, when asked, on the downlink too), and either a
// scripted ground station (MavPeer, from the payload's loopback tests) or the real skytrack-gcs. Free
// ports, a private folder, every process stopped when the fixture goes.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "mav_peer.hpp"
#include "skytrack/protocol/messages.hpp"
#include "skytrack/protocol/signing.hpp"
#include "skytrack/test/mav_messages.hpp"
#include "skytrack/test/paths.hpp"
#include "skytrack/test/ports.hpp"
#include "skytrack/test/process.hpp"
#include "skytrack/transfer/frame_transfer.hpp"

namespace skytrack::test {

inline protocol::SigningKey e2e_key() { return protocol::SigningKey::from_passphrase("skytrack e2e"); }

// The generated enums' wire values, to compare with the integer fields of received messages.
constexpr std::uint8_t kStateTracking = std::to_underlying(protocol::SkytrackTrackerState::TRACKING);
constexpr std::uint8_t kStateCoasting = std::to_underlying(protocol::SkytrackTrackerState::COASTING);
constexpr std::uint8_t kStateLost = std::to_underlying(protocol::SkytrackTrackerState::LOST);

// One row of the payload's --truth-csv (the simulator's ground truth for a frame it delivered).
struct Truth {
  std::uint64_t frame_id = 0;
  double time_s = 0;
  double x = 0, y = 0;            // target centre, image px
  double box_x = 0, box_y = 0, box_w = 0, box_h = 0;
  bool visible = false;
  bool occluded = false;
};

inline std::vector<std::string> csv_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s{line};
  for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
  return cells;
}

// The rows of a CSV file the payload writes, as cells, the header left out, and so is a last row
// still being written (fewer than `cells` cells).
inline std::vector<std::vector<std::string>> csv_rows(const std::filesystem::path& csv, std::size_t cells) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in{csv};
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (auto f = csv_cells(line); f.size() >= cells) rows.push_back(std::move(f));
  }
  return rows;
}

inline std::map<std::uint64_t, Truth> read_truth(const std::filesystem::path& csv) {
  std::map<std::uint64_t, Truth> out;
  for (const auto& f : csv_rows(csv, 12)) {
    Truth t;
    t.frame_id = std::stoull(f[0]);
    t.time_s = std::stod(f[2]);
    t.x = std::stod(f[3]);
    t.y = std::stod(f[4]);
    t.box_x = std::stod(f[5]);
    t.box_y = std::stod(f[6]);
    t.box_w = std::stod(f[7]);
    t.box_h = std::stod(f[8]);
    t.occluded = f[10] == "1";
    t.visible = f[11] == "1";
    out[t.frame_id] = t;
  }
  return out;
}

// One row of the payload's --crop-csv: where a crop: frame's window lay in its source frame.
struct CropRow {
  std::uint64_t frame_id = 0;
  std::uint64_t source_index = 0;  // 0-based index of the source frame
  double x = 0, y = 0, width = 0, height = 0;  // the window, source px
};

inline std::map<std::uint64_t, CropRow> read_crop_windows(const std::filesystem::path& csv) {
  std::map<std::uint64_t, CropRow> out;
  for (const auto& f : csv_rows(csv, 8)) {
    CropRow r;
    r.frame_id = std::stoull(f[0]);
    r.source_index = std::stoull(f[1]);
    r.x = std::stod(f[2]);
    r.y = std::stod(f[3]);
    r.width = std::stod(f[4]);
    r.height = std::stod(f[5]);
    out[r.frame_id] = r;
  }
  return out;
}

struct SystemOptions {
  std::string world_yaml;                 // the sim world ("" = the embedded default)
  bool autonomous = false;                // stored template (the sim's car) + autostart
  bool uplink_through_link = true;        // skytrack-link between the ground and the payload's uplink
  std::vector<std::string> uplink_flags;  // its faults, e.g. {"--loss-pct", "0.1"} (per byte: see below)
  // The pass-through is a serial line: its faults act on bytes (skytrack-link --framing bytes), so frames
  // arrive cut and merged and the payload's parser resynchronises. "auto" = whole frames (a packet radio).
  std::string uplink_framing = "bytes";
  bool downlink_through_link = false;     // a second skytrack-link on the downlink (the 2.4 GHz link)
  std::vector<std::string> downlink_flags;
  std::uint32_t seed = 1;
  std::string extra_yaml;                 // appended to the payload config
  double payload_uplink_bps = 0;          // the payload's links.uplink_bps for its answers (0 = its default)
  std::string gimbal_yaml = "{ backend: sim }";  // the payload config's gimbal section
  std::string camera_uri;                 // "" = the sim (world_yaml); else e.g. "crop:images:DIR/img"
  bool start_payload = true;              // false: the test calls start_payload() (after binding its ground side)
  bool signing_required = true;           // false: the payload takes unsigned frames (peers without the key)
  bool link_verifies = false;             // the skytrack-link processes get the key (--key): a new sender's
                                          // frames must verify (without: a good checksum is enough)
};

class System {
 public:
  explicit System(SystemOptions o) : options_{std::move(o)} {
    std::cout << "seed=" << options_.seed << "\n";
    key_path_ = dir_ / "e2e.key";
    (void)e2e_key().save(key_path_);
    payload_up_ = free_udp_port();
    ground_down_ = free_udp_port();
    std::uint16_t payload_down_target = ground_down_;
    ground_up_target_ = payload_up_;
    if (options_.uplink_through_link) {
      const auto a = free_udp_port();
      const auto b = free_udp_port();
      std::vector<std::string> flags{"--framing", options_.uplink_framing};
      flags.insert(flags.end(), options_.uplink_flags.begin(), options_.uplink_flags.end());
      start_link("link-up", a, payload_up_, b, flags);
      ground_up_target_ = a;
    }
    if (options_.downlink_through_link) {
      const auto a = free_udp_port();
      const auto b = free_udp_port();
      start_link("link-down", a, ground_down_, b, options_.downlink_flags);
      payload_down_target = a;
    }
    std::string camera = "sim:";
    if (!options_.world_yaml.empty()) {
      std::ofstream{dir_ / "world.yaml"} << options_.world_yaml;
      camera = "sim:" + (dir_ / "world.yaml").string();
    }
    if (!options_.camera_uri.empty()) camera = options_.camera_uri;
    std::ofstream cfg{dir_ / "payload.yaml"};
    cfg << "camera: { uri: \"" << camera << "\" }\n"
        << "gimbal: " << options_.gimbal_yaml << "\n"
        << "links:\n"
        << "  downlink: \"udp:127.0.0.1:" << payload_down_target << "\"\n"
        << "  uplink: \"udpin:127.0.0.1:" << payload_up_ << "\"\n"
        << (options_.payload_uplink_bps > 0 ? "  uplink_bps: " + std::to_string(options_.payload_uplink_bps) + "\n" : "")
        << "signing: { required: " << (options_.signing_required ? "true" : "false") << ", key_file: \""
        << key_path_.string() << "\", state_file: \"" << (dir_ / "payload.signing").string() << "\" }\n"
        << "stats: { print_interval_s: 0 }\n";
    if (options_.autonomous) {
      cfg << "mode: { template: \"" << (dir_ / "template.png").string()
          << "\", autostart: true, generate_template_from_sim: true }\n";
    }
    cfg << options_.extra_yaml;
    cfg.close();
    if (options_.start_payload) start_payload();
  }

  void start_payload() {
    std::vector<std::string> argv{program("skytrack-payload").string(), "--config", (dir_ / "payload.yaml").string(),
                                  "--truth-csv", truth_path().string()};
    if (options_.camera_uri.starts_with("crop:")) {
      argv.insert(argv.end(), {"--crop-csv", crop_path().string()});
    }
    payload_ = std::make_unique<Process>("payload-" + std::to_string(++payload_starts_), argv, dir_.path());
  }

  // The scripted ground station: listens on the downlink, sends (signed) to the uplink entry.
  MavPeer& peer() {
    if (!peer_) peer_ = std::make_unique<MavPeer>(ground_down_, ground_up_target_, e2e_key());
    return *peer_;
  }
  Process& payload() { return *payload_; }
  Process& link(const std::string& name) { return *links_.at(name); }
  [[nodiscard]] const std::filesystem::path& dir() const { return dir_.path(); }
  [[nodiscard]] std::filesystem::path truth_path() const { return dir_ / "truth.csv"; }
  // With a crop: camera, where each frame's window lay in its source frame (the payload's --crop-csv).
  [[nodiscard]] std::filesystem::path crop_path() const { return dir_ / "crop.csv"; }
  [[nodiscard]] const std::filesystem::path& key_path() const { return key_path_; }
  [[nodiscard]] std::uint16_t ground_down_port() const { return ground_down_; }
  [[nodiscard]] std::uint16_t ground_up_target() const { return ground_up_target_; }
  [[nodiscard]] std::uint16_t payload_uplink_port() const { return payload_up_; }
  [[nodiscard]] std::map<std::uint64_t, Truth> truth() const { return read_truth(truth_path()); }

  // Says hello (a GCS heartbeat, so the payload's udpin socket learns where to answer) until the
  // payload's heartbeat arrives.
  bool wait_for_payload(std::chrono::seconds timeout = std::chrono::seconds{40}) {
    const auto hb = gcs_heartbeat();
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      peer().send(hb);
      if (peer().wait_message<protocol::msg::Heartbeat>(std::chrono::milliseconds{500},
                                                       [](const auto& h) { return h.type == std::to_underlying(protocol::MavType::CAMERA); }))
        return true;
      if (!payload_->running()) break;
    }
    ADD_FAILURE() << "payload did not come up:\n" << payload_->stderr_text();
    return false;
  }

  // An autonomous payload up (see wait_for_payload) and its tracker then reporting TRACKING within `timeout`.
  bool wait_for_autonomous_tracking(std::chrono::seconds timeout = std::chrono::seconds{30}) {
    if (!wait_for_payload()) return false;
    return peer().wait_message<protocol::msg::SkytrackTrackerStatus>(timeout,
                                                                     [](const auto& s) { return s.state == kStateTracking; })
        .has_value();
  }

 private:
  void start_link(const std::string& name, std::uint16_t a, std::uint16_t b_target, std::uint16_t b_local,
                  const std::vector<std::string>& flags) {
    std::vector<std::string> argv{program("skytrack-link").string(), "--a", "udpin:127.0.0.1:" + std::to_string(a),
                                  "--b", "udp:127.0.0.1:" + std::to_string(b_target) + "@" + std::to_string(b_local),
                                  "--seed", std::to_string(options_.seed)};
    if (options_.link_verifies) argv.insert(argv.end(), {"--key", key_path_.string()});
    argv.insert(argv.end(), flags.begin(), flags.end());
    links_[name] = std::make_unique<Process>(name, argv, dir_.path());
    if (!links_[name]->wait_for_output("skytrack-link ready", std::chrono::seconds{10}))
      ADD_FAILURE() << name << " did not start: " << links_[name]->stderr_text();
  }

  SystemOptions options_;
  TempDir dir_{"skytrack-e2e"};
  std::filesystem::path key_path_;
  std::uint16_t payload_up_ = 0;
  std::uint16_t ground_down_ = 0;
  std::uint16_t ground_up_target_ = 0;
  int payload_starts_ = 0;
  std::map<std::string, std::unique_ptr<Process>> links_;
  std::unique_ptr<Process> payload_;
  std::unique_ptr<MavPeer> peer_;
};

// Tracker statuses seen on the downlink since `from`, in arrival order.
inline std::vector<protocol::msg::SkytrackTrackerStatus> statuses(const MavPeer& peer, std::size_t from = 0) {
  std::vector<protocol::msg::SkytrackTrackerStatus> out;
  const auto& r = peer.received();
  for (std::size_t i = from; i < r.size(); ++i) {
    if (auto s = r[i].frame.as<protocol::msg::SkytrackTrackerStatus>()) out.push_back(*s);
  }
  return out;
}

inline double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size()) - 1, p * static_cast<double>(v.size())))];
}


}  // namespace skytrack::test
