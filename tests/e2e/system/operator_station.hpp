#pragma once
// The operator's ground station inside the test process: the real skytrack-gcs library (gcs::Station =
// GroundStation + GroundLink + session folder, what `skytrack-gcs console` and `run` drive) on a System's
// links, signing its uplink with the System's key. It lives in the test process because SDL's virtual
// joystick exists only in the process that attaches it. Every MAVLink frame both ways is also kept here,
// decoded, with the time it was sent or read, so a test can look at the wire.
#include <cmath>
#include <functional>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "skytrack/gcs/client/station.hpp"
#include "skytrack/protocol/frame.hpp"
#include "system.hpp"

namespace skytrack::test {

struct WireFrame {
  protocol::Frame frame;
  bool outgoing = false;
  MonoTime at;  // sent (handed to the uplink sender) or read from the socket
};

// The ground station's configuration for `sys`: its downlink port, the uplink entry (the link, or the
// payload itself), the shared key; no frames written to the session folder.
inline gcs::GcsConfig operator_config(const System& sys) {
  gcs::GcsConfig c;
  c.links.downlink = "udpin:127.0.0.1:" + std::to_string(sys.ground_down_port());
  c.links.uplink = "udp:127.0.0.1:" + std::to_string(sys.ground_up_target());
  c.signing.key_file = sys.key_path().string();
  c.session.root = sys.dir() / "gcs-sessions";
  c.session.write_frames = false;
  c.session.write_overlays = false;
  return c;
}

class OperatorStation {
 public:
  explicit OperatorStation(const gcs::GcsConfig& config) {
    if (const auto bad = config.validate(); !bad.empty()) {
      throw std::runtime_error("ground station config: " + skytrack::to_string(bad));
    }
    auto s = gcs::Station::open(config, clock_, "e2e");
    if (!s) throw std::runtime_error("ground station: " + s.error());
    station_ = std::move(*s);
    auto* session = &station_->session();
    // Station's own tap writes the session tlog; this one does that too, and keeps the decoded frame.
    station_->link().set_frame_tap([this, session](std::span<const std::uint8_t> bytes, bool outgoing) {
      session->record_mavlink(bytes, clock_.wall_now());
      if (auto f = protocol::decode_frame(bytes)) wire_.push_back({std::move(*f), outgoing, clock_.now()});
    });
    station_->set_on_event([this](const std::string& text) {
      std::cout << "  [gcs " << seconds_between(start_, clock_.now()) << " s] " << text << "\n";
    });
  }

  [[nodiscard]] gcs::Station& station() { return *station_; }
  [[nodiscard]] gcs::GroundStation& gs() { return station_->station(); }
  [[nodiscard]] const SystemClock& clock() const { return clock_; }
  [[nodiscard]] MonoTime now() const { return clock_.now(); }
  [[nodiscard]] const std::vector<WireFrame>& wire() const { return wire_; }

  // Runs the ground station's event loop for `d`, calling `each` after every turn (at most 10 ms apart), the
  // way the console's main loop reads the joystick between turns.
  void run_for(std::chrono::nanoseconds d, const std::function<void()>& each = {}) {
    (void)run_until([] { return false; }, d, each);
  }
  bool run_until(const std::function<bool()>& done, std::chrono::nanoseconds timeout,
                 const std::function<void()>& each = {}) {
    const auto end = clock_.now() + timeout;
    while (!done()) {
      if (clock_.now() >= end) return false;
      station_->spin(std::chrono::milliseconds{10});
      if (each) each();
    }
    return true;
  }

 private:
  SystemClock clock_;
  MonoTime start_ = clock_.now();
  std::unique_ptr<gcs::Station> station_;
  std::vector<WireFrame> wire_;
};

// One GIMBAL_DEVICE_ATTITUDE_STATUS from the payload: angles from its quaternion (yaw = pan, pitch = tilt,
// as the payload builds it), rates as sent.
struct AttitudeSample {
  MonoTime at;               // read by the ground station
  std::uint32_t boot_ms = 0;  // the payload's time when it sent it
  double pan = 0, tilt = 0, pan_rate = 0, tilt_rate = 0;  // rad, rad/s
};

inline std::vector<AttitudeSample> attitudes(const std::vector<WireFrame>& wire, std::size_t from = 0) {
  std::vector<AttitudeSample> out;
  for (std::size_t i = from; i < wire.size(); ++i) {
    const auto& w = wire[i];
    if (w.outgoing) continue;
    const auto m = w.frame.as<protocol::msg::GimbalDeviceAttitudeStatus>();
    if (!m) continue;
    const double qw = m->q[0], qx = m->q[1], qy = m->q[2], qz = m->q[3];
    AttitudeSample s;
    s.at = w.at;
    s.boot_ms = m->time_boot_ms;
    s.tilt = std::asin(std::clamp(2 * (qw * qy - qz * qx), -1.0, 1.0));
    s.pan = std::atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz));
    s.pan_rate = m->angular_velocity_z;
    s.tilt_rate = m->angular_velocity_y;
    out.push_back(s);
  }
  return out;
}

// The payload's time_boot_ms on the ground station's clock: the smallest (read time - send time) over the
// samples given (read promptly, on the direct downlink) is the offset; what stays is the downlink's latency
// floor, well under a millisecond on 127.0.0.1.
class PayloadTime {
 public:
  explicit PayloadTime(const std::vector<AttitudeSample>& prompt) {
    for (const auto& s : prompt) {
      const auto off = s.at - MonoTime{} - std::chrono::milliseconds{s.boot_ms};
      if (!offset_ || off < *offset_) offset_ = off;
    }
  }
  [[nodiscard]] bool known() const { return offset_.has_value(); }
  [[nodiscard]] MonoTime at(std::uint32_t boot_ms) const {
    return MonoTime{} + *offset_ + std::chrono::milliseconds{boot_ms};
  }

 private:
  std::optional<std::chrono::nanoseconds> offset_;
};

inline double ms_between(MonoTime a, MonoTime b) { return seconds_between(a, b) * 1e3; }

}  // namespace skytrack::test
