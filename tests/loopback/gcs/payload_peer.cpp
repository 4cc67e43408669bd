// gcs_payload_peer: a scripted stand-in for skytrack-payload, for the ground station's loopback tests.
// It speaks real MAVLink 2 over UDP (the protocol library's encoder, parser and signing), behaves the
// way the payload's protocol says (acks, selection results, template ACKs, tracker status, frames), and
// writes one line per thing it received to --log so a test can check exactly what the ground sent.
//
//   --downlink-port P   send telemetry/frames to 127.0.0.1:P
//   --uplink-port P     receive commands on 127.0.0.1:P (replies go back to the sender)
//   --mode normal|silent|deaf   silent: sends nothing, answers nothing; deaf: heartbeats only
//   --drop-commands N   ignore the first N COMMAND_LONGs (the ground must retry)
//   --key FILE          refuse unsigned uplink frames (counted in SKYTRACK_LINK_STATS), and sign what it
//                       sends, as the payload does: link id 0 on the uplink, 1 on the downlink
//   --sign-downlink no  with --key, send the downlink unsigned all the same (a camera that does not sign)
//   --start-delay-ms D  start talking only after D ms (a late payload)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <thread>
#include <utility>

#include "skytrack/protocol/frame.hpp"
#include "skytrack/protocol/parser.hpp"
#include "skytrack/protocol/signing.hpp"
#include "skytrack/shared/udp.hpp"
#include "skytrack/transfer/frame_transfer.hpp"
#include "skytrack/transfer/template_upload.hpp"

namespace msg = skytrack::protocol::msg;
namespace protocol = skytrack::protocol;
using protocol::MavCmd;
using protocol::MavResult;
using State = protocol::SkytrackTrackerState;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

struct Options {
  std::uint16_t downlink_port = 14550, uplink_port = 14555;
  std::string mode = "normal", log = "/dev/stdout", key, sign_downlink = "yes";
  int drop_commands = 0, start_delay_ms = 0;
};

class Peer {
 public:
  explicit Peer(Options o) : o_{std::move(o)}, log_{o_.log, std::ios::app}, cam_{1, 100}, cam_up_{1, 100}, gimbal_{1, 154}, gimbal_up_{1, 154} {}
  int run();

 private:
  template <class M>
  void down(const M& m, skytrack::protocol::Encoder& e) {
    const auto f = e.encode(m);
    (void)downlink_->write(f.span());
  }
  template <class M>
  void reply(const M& m, skytrack::protocol::Encoder& e) {
    const auto f = e.encode(m);
    (void)uplink_->write(f.span());
  }
  void note(const std::string& s) {
    log_ << s << "\n";
    log_.flush();
  }
  void on_frame(const skytrack::protocol::Frame& f);
  void on_command(const msg::CommandLong& c);
  void periodic(Clock::time_point now);
  // Like the payload: gimbal commands are answered by the gimbal component, the rest by the camera.
  void ack(std::uint16_t command, MavResult result) {
    msg::CommandAck a;
    a.command = command;
    a.result = std::to_underlying(result);
    a.target_system = 255;
    a.target_component = std::to_underlying(protocol::MavComponent::MISSIONPLANNER);
    reply(a, command == std::to_underlying(MavCmd::DO_GIMBAL_MANAGER_PITCHYAW) ? gimbal_up_ : cam_up_);
  }
  void send_param(std::size_t i) {
    msg::ParamValue v;
    skytrack::protocol::wire::set_text(v.param_id, params_[i].first);
    v.param_value = params_[i].second;
    v.param_type = std::to_underlying(protocol::MavParamType::REAL32);
    v.param_count = static_cast<std::uint16_t>(params_.size());
    v.param_index = static_cast<std::uint16_t>(i);
    reply(v, cam_up_);
  }

  Options o_;
  std::ofstream log_;
  std::unique_ptr<skytrack::link::UdpTransport> downlink_, uplink_;
  skytrack::protocol::Encoder cam_, cam_up_, gimbal_, gimbal_up_;  // one sequence counter per link
  skytrack::protocol::StreamParser parser_;
  skytrack::SystemClock clock_;
  std::optional<skytrack::protocol::Verifier> verifier_;
  std::optional<skytrack::protocol::Signer> up_signer_, down_signer_;
  skytrack::transfer::TemplateReceiver templates_;
  State state_ = State::IDLE;
  Clock::time_point acquire_until_{};
  std::uint32_t frame_id_ = 1000;
  std::deque<std::uint32_t> sent_frames_;
  double pitch_deg_ = 0, yaw_deg_ = 0;
  int commands_seen_ = 0;
  std::uint32_t rejected_ = 0;
  bool gcs_seen_ = false;
  std::vector<std::pair<std::string, float>> params_{{"TRK_THRESH", 0.9f}, {"TRK_SIGMA", 0.4f}, {"TRK_ROT_STEP", 10.f}};
  Clock::time_point last_hb_{}, last_status_{}, last_frame_{}, last_att_{}, last_stats_{};
};

void Peer::on_command(const msg::CommandLong& c) {
  note("COMMAND " + std::to_string(c.command) + " confirmation=" + std::to_string(c.confirmation) + " target=" +
       std::to_string(c.target_component) + " p1=" + std::to_string(c.param1) + " p2=" + std::to_string(c.param2));
  if (commands_seen_++ < o_.drop_commands) return;
  switch (static_cast<MavCmd>(c.command)) {
    case MavCmd::REQUEST_MESSAGE: {
      ack(c.command, MavResult::ACCEPTED);
      if (static_cast<std::uint32_t>(c.param1) == msg::CameraInformation::ID) {
        msg::CameraInformation ci;
        ci.flags = std::to_underlying(protocol::CameraCapFlags::HAS_TRACKING_POINT) |
                   std::to_underlying(protocol::CameraCapFlags::HAS_TRACKING_RECTANGLE);
        ci.resolution_h = 320;
        ci.resolution_v = 240;
        reply(ci, cam_up_);
      }
      break;
    }
    case MavCmd::CAMERA_TRACK_POINT:
    case MavCmd::CAMERA_TRACK_RECTANGLE:
      ack(c.command, MavResult::ACCEPTED);
      state_ = State::ACQUIRING;
      acquire_until_ = Clock::now() + 500ms;
      break;
    case MavCmd::CAMERA_STOP_TRACKING:
      ack(c.command, MavResult::ACCEPTED);
      state_ = State::IDLE;
      break;
    case MavCmd::DO_GIMBAL_MANAGER_PITCHYAW:
      ack(c.command, MavResult::ACCEPTED);
      if (std::isfinite(c.param1)) pitch_deg_ = c.param1;
      if (std::isfinite(c.param2)) yaw_deg_ = c.param2;
      break;
    default: ack(c.command, MavResult::UNSUPPORTED); break;
  }
}

void Peer::on_frame(const skytrack::protocol::Frame& f) {
  if (verifier_) {
    if (auto r = verifier_->check(f); !r) {
      ++rejected_;
      note(std::string{"REJECTED "} + std::string{skytrack::protocol::to_string(r.error())});
      return;
    }
  }
  (void)uplink_->adopt_source();  // like the payload: answers go to a sender whose frame passed
  if (o_.mode == "deaf") return;
  const auto m = f.decode();
  if (!m) return;
  const auto now = Clock::now();
  if (auto hb = f.as<msg::Heartbeat>()) {
    if (!gcs_seen_) note("HEARTBEAT from " + std::to_string(f.sysid) + "/" + std::to_string(f.compid) +
                         (f.is_signed() ? " signed" : " unsigned"));
    gcs_seen_ = true;
  } else if (auto c = f.as<msg::CommandLong>()) {
    on_command(*c);
  } else if (auto t = f.as<msg::Timesync>()) {
    if (t->tc1 == 0) {
      msg::Timesync r;
      r.tc1 = std::chrono::duration_cast<std::chrono::nanoseconds>(now.time_since_epoch()).count();
      r.ts1 = t->ts1;
      reply(r, cam_up_);
    }
  } else if (auto s = f.as<msg::SkytrackTrackSelection>()) {
    note("SELECTION request=" + std::to_string(s->request_id) + " frame=" + std::to_string(s->frame_id) + " x=" +
         std::to_string(s->x) + " y=" + std::to_string(s->y) + " w=" + std::to_string(s->width) + " h=" +
         std::to_string(s->height) + " fw=" + std::to_string(s->frame_width) + " fh=" + std::to_string(s->frame_height));
    msg::SkytrackSelectionResult r;
    r.target_system = 255;
    r.request_id = s->request_id;
    r.frame_id = s->frame_id;
    const bool known = std::find(sent_frames_.begin(), sent_frames_.end(), s->frame_id) != sent_frames_.end();
    r.result = std::to_underlying(known ? protocol::SkytrackSelectionStatus::ACCEPTED
                                        : protocol::SkytrackSelectionStatus::UNKNOWN_FRAME);
    if (known) {
      state_ = State::ACQUIRING;
      acquire_until_ = now + 300ms;
    }
    reply(r, cam_up_);
  } else if (auto b = f.as<msg::SkytrackTemplateBegin>()) {
    if (auto a = templates_.on_begin(*b, f.sysid, f.compid, clock_.now())) reply(*a, cam_up_);
  } else if (auto ch = f.as<msg::SkytrackTemplateChunk>()) {
    if (auto a = templates_.on_chunk(*ch, clock_.now())) reply(*a, cam_up_);
    if (auto img = templates_.take_completed()) {
      note("TEMPLATE " + std::to_string(img->width) + "x" + std::to_string(img->height) + " bytes=" +
           std::to_string(img->bytes.size()));
      reply(templates_.finish(protocol::SkytrackTransferStatus::COMPLETE), cam_up_);
      state_ = State::ACQUIRING;
      acquire_until_ = now + 300ms;
    }
  } else if (auto mc = f.as<msg::GimbalManagerSetManualControl>()) {
    note("MANUAL pitch_rate=" + std::to_string(mc->pitch_rate) + " yaw_rate=" + std::to_string(mc->yaw_rate) +
         " device=" + std::to_string(mc->gimbal_device_id));
    yaw_deg_ += mc->yaw_rate * 2.0;
    pitch_deg_ += mc->pitch_rate * 2.0;
  } else if (f.as<msg::ParamRequestList>()) {
    for (std::size_t i = 0; i < params_.size(); ++i) send_param(i);
  } else if (auto pr = f.as<msg::ParamRequestRead>()) {
    for (std::size_t i = 0; i < params_.size(); ++i) {
      if (params_[i].first == skytrack::protocol::wire::text(pr->param_id)) send_param(i);
    }
  } else if (auto ps = f.as<msg::ParamSet>()) {
    const std::string name{skytrack::protocol::wire::text(ps->param_id)};
    note("PARAM_SET " + name + "=" + std::to_string(ps->param_value));
    for (std::size_t i = 0; i < params_.size(); ++i) {
      if (params_[i].first != name) continue;
      if (ps->param_value >= 0 && ps->param_value <= 100) params_[i].second = ps->param_value;
      send_param(i);
    }
  }
}

void Peer::periodic(Clock::time_point now) {
  if (state_ == State::ACQUIRING && now >= acquire_until_) state_ = State::TRACKING;
  if (now - last_hb_ >= 1s) {
    last_hb_ = now;
    msg::Heartbeat hb;
    hb.type = std::to_underlying(protocol::MavType::CAMERA);
    hb.autopilot = std::to_underlying(protocol::MavAutopilot::INVALID);
    hb.system_status = std::to_underlying(protocol::MavState::ACTIVE);
    down(hb, cam_);
    hb.type = std::to_underlying(protocol::MavType::GIMBAL);
    down(hb, gimbal_);
  }
  if (o_.mode == "deaf") return;
  if (now - last_status_ >= 100ms) {
    last_status_ = now;
    ++frame_id_;
    const double t = std::chrono::duration<double>(now.time_since_epoch()).count();
    msg::SkytrackTrackerStatus s;
    s.frame_id = frame_id_;
    s.state = std::to_underlying(state_);
    s.frame_width = 320;
    s.frame_height = 240;
    const bool found = state_ == State::TRACKING;
    s.x = found ? static_cast<float>(160 + 4 * std::sin(t)) : std::nanf("");
    s.y = found ? static_cast<float>(120 + 3 * std::cos(t)) : std::nanf("");
    s.box_width = 36;
    s.box_height = 22;
    s.score = found ? 0.95f : std::nanf("");
    s.rotation_deg = 10;
    s.scale = 1;
    s.window_x = 120;
    s.window_y = 90;
    s.window_width = 80;
    s.window_height = 60;
    s.fps = 25;
    s.latency_ms = 40;
    s.mode = std::to_underlying(found ? protocol::SkytrackMode::OPERATOR : protocol::SkytrackMode::IDLE);
    down(s, cam_);
  }
  if (now - last_frame_ >= 500ms) {
    last_frame_ = now;
    cv::Mat img(240, 320, CV_8UC3);
    for (int y = 0; y < img.rows; ++y) img.row(y).setTo(cv::Scalar(60 + y / 4, 90, 60));
    cv::rectangle(img, cv::Rect{142, 109, 36, 22}, cv::Scalar{220, 220, 220}, cv::FILLED);
    cv::putText(img, std::to_string(frame_id_), {4, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar{255, 255, 255});
    std::vector<std::uint8_t> jpeg;
    cv::imencode(".jpg", img, jpeg);
    skytrack::transfer::FrameHeader h{frame_id_, 0, 320, 240};
    for (const auto& c : skytrack::transfer::chunk_frame(h, jpeg)) down(c, cam_);
    sent_frames_.push_back(frame_id_);
    while (sent_frames_.size() > 20) sent_frames_.pop_front();
  }
  if (now - last_att_ >= 200ms) {
    last_att_ = now;
    msg::GimbalDeviceAttitudeStatus a;
    const double p = pitch_deg_ * M_PI / 180 / 2, yw = yaw_deg_ * M_PI / 180 / 2;
    a.q = {static_cast<float>(std::cos(p) * std::cos(yw)), static_cast<float>(-std::sin(p) * std::sin(yw)),
           static_cast<float>(std::sin(p) * std::cos(yw)), static_cast<float>(std::cos(p) * std::sin(yw))};
    a.gimbal_device_id = std::to_underlying(protocol::MavComponent::GIMBAL);
    down(a, gimbal_);
  }
  if (now - last_stats_ >= 1s) {
    last_stats_ = now;
    msg::SkytrackLinkStats st;
    st.link = std::to_underlying(protocol::SkytrackLinkId::UPLINK);
    st.rx_rejected = rejected_;
    down(st, cam_);
  }
  if (auto a = templates_.poll(clock_.now())) reply(*a, cam_up_);
}

int Peer::run() {
  using skytrack::link::UdpAddress;
  using skytrack::link::UdpOptions;
  auto down = skytrack::link::UdpTransport::open(UdpOptions{UdpAddress{0x7F000001, 0}, UdpAddress{0x7F000001, o_.downlink_port}, 0});
  auto up = skytrack::link::UdpTransport::open(UdpOptions{UdpAddress{0x7F000001, o_.uplink_port}, std::nullopt, 0});
  if (!down || !up) {
    std::cerr << "payload_peer: cannot open sockets\n";
    return 2;
  }
  downlink_ = std::move(*down);
  uplink_ = std::move(*up);
  if (!o_.key.empty()) {
    auto key = skytrack::protocol::SigningKey::load(o_.key);
    if (!key) {
      std::cerr << "payload_peer: key: " << skytrack::protocol::to_string(key.error()) << "\n";
      return 2;
    }
    verifier_.emplace(*key, skytrack::protocol::SigningPolicy::require_signed, clock_);
    up_signer_.emplace(std::move(*skytrack::protocol::Signer::create(*key, 0, clock_)));
    cam_up_.set_signer(&*up_signer_);
    gimbal_up_.set_signer(&*up_signer_);
    if (o_.sign_downlink != "no") {
      down_signer_.emplace(std::move(*skytrack::protocol::Signer::create(*key, 1, clock_)));
      cam_.set_signer(&*down_signer_);
      gimbal_.set_signer(&*down_signer_);
    }
  }
  note("READY");
  std::this_thread::sleep_for(std::chrono::milliseconds{o_.start_delay_ms});
  std::array<std::uint8_t, 65536> buf;
  while (true) {
    const auto now = Clock::now();
    if (o_.mode != "silent") periodic(now);
    for (;;) {
      auto n = uplink_->read(buf);
      if (!n || *n == 0) break;
      if (o_.mode == "silent") continue;
      parser_.feed(std::span<const std::uint8_t>{buf.data(), *n}, [&](const auto& f) { on_frame(f); });
    }
    std::this_thread::sleep_for(5ms);
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--downlink-port") o.downlink_port = static_cast<std::uint16_t>(std::stoi(v));
    else if (k == "--uplink-port") o.uplink_port = static_cast<std::uint16_t>(std::stoi(v));
    else if (k == "--mode") o.mode = v;
    else if (k == "--log") o.log = v;
    else if (k == "--key") o.key = v;
    else if (k == "--sign-downlink") o.sign_downlink = v;
    else if (k == "--drop-commands") o.drop_commands = std::stoi(v);
    else if (k == "--start-delay-ms") o.start_delay_ms = std::stoi(v);
    else {
      std::cerr << "payload_peer: unknown option " << k << "\n";
      return 2;
    }
  }
  return Peer{o}.run();
}
