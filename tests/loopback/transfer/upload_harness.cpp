#include "upload_harness.hpp"

#include <cmath>
#include <csignal>
#include <optional>
#include <random>
#include <set>
#include <tuple>
#include <utility>

#include "skytrack/protocol/frame.hpp"
#include "skytrack/protocol/messages.hpp"
#include "skytrack/protocol/paced_sender.hpp"
#include "skytrack/protocol/parser.hpp"
#include "skytrack/protocol/signing.hpp"
#include "skytrack/test/event_loop.hpp"
#include "skytrack/test/mav_messages.hpp"
#include "skytrack/test/paths.hpp"
#include "skytrack/test/ports.hpp"
#include "skytrack/test/process.hpp"
#include "skytrack/test/udp.hpp"

namespace skytrack::test {
namespace {

using namespace std::chrono_literals;
namespace msg = protocol::msg;

constexpr std::uint8_t kPayloadSystem = 1;
constexpr std::uint8_t kCameraComponent = std::to_underlying(protocol::MavComponent::CAMERA);
constexpr std::uint8_t kGimbalComponent = std::to_underlying(protocol::MavComponent::GIMBAL);

// A strict receiving end: parser and verifier, telling a refused replay that is a copy of a frame it
// accepted before (the link duplicated it) from one it never saw (a frame that left out of order).
struct StrictReceiver {
  explicit StrictReceiver(const protocol::SigningKey& key, const Clock& clock)
      : verifier{key, protocol::SigningPolicy::require_signed, clock} {}
  protocol::StreamParser parser;
  protocol::Verifier verifier;
  std::set<std::tuple<std::uint8_t, std::uint8_t, std::uint8_t, std::uint64_t>> accepted;
  std::uint64_t copies = 0;
  std::uint64_t refused_new = 0;

  // Reads every datagram waiting on `t` into the parser and hands out verified frames.
  template <typename F>
  void drain(link::Transport& t, F&& on_frame) {
    std::array<std::uint8_t, 2048> buf{};
    for (;;) {
      auto n = t.read(buf);
      if (!n || *n == 0) return;
      parser.feed(std::span{buf.data(), *n}, [&](const protocol::Frame& f) {
        const auto ok = verifier.check(f);
        if (!f.signature) return;
        const auto id = std::tuple{f.sysid, f.compid, f.signature->link_id, f.signature->timestamp};
        if (ok) {
          accepted.insert(id);
          (void)t.adopt_source();  // answers go to a sender whose frame verified (the payload's rule)
          on_frame(f);
        } else if (ok.error() == protocol::Rejection::replay) {
          ++(accepted.contains(id) ? copies : refused_new);
        }
      });
    }
  }
};

link::RateLimiterConfig limiter_config(double rate_bps) {
  link::RateLimiterConfig rl;
  rl.bits_per_second = rate_bps;
  return rl;
}

protocol::Signer signer(const protocol::SigningKey& key, std::uint8_t link_id, const Clock& clock) {
  auto s = protocol::Signer::create(key, link_id, clock);
  if (!s) throw std::runtime_error("signer");
  return std::move(*s);
}

struct Ports {
  std::uint16_t ground;   // the ground's socket, which sends to the link's A side
  std::uint16_t link_a;
  std::uint16_t payload;  // replies go back to the link's B socket
};

// Both ends of the signed link: the ground's and the payload's socket, signer (a key from the seed),
// strict receiver and paced sender at the line rate.
struct SignedEnds {
  SignedEnds(const UploadRun& run, link::EventLoop& loop, const Clock& clock, Ports ports)
      : ground{loopback_udp(ports.ground, ports.link_a)},
        payload{loopback_udp(ports.payload, std::nullopt)},
        key{protocol::SigningKey::from_passphrase("skytrack loopback " + std::to_string(run.seed))},
        ground_signer{signer(key, 1, clock)},
        payload_signer{signer(key, 2, clock)},
        at_payload{key, clock},
        at_ground{key, clock},
        uplink{loop, *ground, limiter_config(run.rate_bps), kGcsSystem, &ground_signer},
        downlink{loop, *payload, limiter_config(run.rate_bps), kPayloadSystem, &payload_signer} {}
  std::unique_ptr<link::UdpTransport> ground;
  std::unique_ptr<link::UdpTransport> payload;
  protocol::SigningKey key;
  protocol::Signer ground_signer;
  protocol::Signer payload_signer;
  StrictReceiver at_payload;
  StrictReceiver at_ground;
  protocol::PacedSender uplink;
  protocol::PacedSender downlink;
};

// What the receiving ends refused: bad frames at the payload, replays both ways.
void count_refusals(const SignedEnds& ends, UploadOutcome& out) {
  out.frames_rejected = ends.at_payload.verifier.stats().rejected() + ends.at_payload.parser.stats().bad_crc;
  out.replayed_copies = ends.at_payload.copies + ends.at_ground.copies;
  out.replay_refusals = ends.at_payload.refused_new + ends.at_ground.refused_new;
}

// skytrack-link between the ground (A, which listens on link_a) and the payload (B, sent to payload_port
// from link_b), at run.rate_bps with run.link_flags.
std::vector<std::string> link_argv(const UploadRun& run, std::uint16_t link_a, std::uint16_t link_b,
                                   std::uint16_t payload_port) {
  std::vector<std::string> argv{program("skytrack-link").string(),
                                "--a", "udpin:127.0.0.1:" + std::to_string(link_a),
                                "--b", "udp:127.0.0.1:" + std::to_string(payload_port) + "@" + std::to_string(link_b),
                                "--seed", std::to_string(run.seed),
                                "--rate-bps", std::to_string(run.rate_bps)};
  argv.insert(argv.end(), run.link_flags.begin(), run.link_flags.end());
  return argv;
}

// One period of both sides' chatter (UploadRun::chatter_period says what and at which priority).
void send_chatter(protocol::PacedSender& uplink, protocol::PacedSender& downlink) {
  msg::Heartbeat hb{};
  hb.type = std::to_underlying(protocol::MavType::GCS);
  (void)uplink.send(kGcsComponent, hb, link::Priority::command);
  msg::GimbalManagerSetManualControl sp{};
  sp.target_system = kPayloadSystem;
  sp.pitch = sp.yaw = NAN;
  sp.pitch_rate = 0.1F;
  (void)uplink.send(kGcsComponent, sp, link::Priority::setpoint);
  msg::Heartbeat camera{};
  camera.type = std::to_underlying(protocol::MavType::CAMERA);
  (void)downlink.send(kCameraComponent, camera, link::Priority::setpoint);
  (void)downlink.send(kGimbalComponent, msg::Heartbeat{}, link::Priority::setpoint);
  (void)downlink.send(kCameraComponent, msg::CameraTrackingImageStatus{}, link::Priority::bulk);
}

// The payload's receiver on one verified frame: the ACK to send, if any; a completed template is
// compared with what was sent.
std::optional<msg::SkytrackTemplateAck> receive(transfer::TemplateReceiver& receiver, const protocol::Frame& f,
                                                const transfer::TemplateImage& sent, MonoTime now,
                                                UploadOutcome& out) {
  std::optional<msg::SkytrackTemplateAck> ack;
  if (auto b = f.as<msg::SkytrackTemplateBegin>()) ack = receiver.on_begin(*b, f.sysid, f.compid, now);
  if (auto c = f.as<msg::SkytrackTemplateChunk>()) ack = receiver.on_chunk(*c, now);
  if (auto done = receiver.take_completed()) {
    out.byte_identical = done->bytes == sent.bytes && done->width == sent.width;
    ack = receiver.finish(protocol::SkytrackTransferStatus::COMPLETE);
  }
  return ack;
}

}  // namespace

transfer::TemplateImage textured_patch(std::uint16_t width, std::uint16_t height, std::uint32_t seed) {
  transfer::TemplateImage img{width, height, protocol::SkytrackPixelFormat::GREY8,
                              std::vector<std::uint8_t>(std::size_t{width} * height)};
  std::mt19937 rng{seed};
  for (auto& b : img.bytes) b = static_cast<std::uint8_t>(rng());
  return img;
}

double ideal_upload_seconds(const transfer::TemplateImage& image, double rate_bps) {
  constexpr std::size_t kSignedFraming = 12 + 13;
  constexpr std::size_t kChunkHeader = 7;   // transfer_id, chunk_index, targets, data_len
  constexpr std::size_t kBeginPayload = 20;
  const std::size_t chunk = 200;
  const std::size_t chunks = (image.bytes.size() + chunk - 1) / chunk;
  const std::size_t bytes = image.bytes.size() + chunks * (kSignedFraming + kChunkHeader) + kSignedFraming + kBeginPayload;
  return static_cast<double>(bytes) * 10.0 / rate_bps;
}

UploadOutcome run_upload(const UploadRun& run) {
  SystemClock clock;
  const std::uint16_t link_a = free_udp_port();
  const std::uint16_t link_b = free_udp_port();
  const std::uint16_t ground_port = free_udp_port();
  const std::uint16_t payload_port = free_udp_port();

  const auto argv = link_argv(run, link_a, link_b, payload_port);
  Process link_process{"skytrack-link-" + std::to_string(run.seed), argv, run.work_dir};
  if (!link_process.wait_for_output("skytrack-link ready", 10s)) throw std::runtime_error("skytrack-link did not start: " + link_process.stderr_text());

  const auto loop_owner = make_event_loop(clock);
  auto& loop = *loop_owner;
  SignedEnds ends{run, loop, clock, {ground_port, link_a, payload_port}};
  auto& [ground, payload, key, ground_signer, payload_signer, at_payload, at_ground, uplink, downlink] = ends;

  UploadOutcome out;
  uplink.set_on_sent([&](std::span<const std::uint8_t> frame, link::Priority) { out.wire_bytes_sent += frame.size(); });
  auto sender_or = transfer::make_sender(run.image, 1, transfer::SenderConfig{}, clock.now());
  if (!sender_or) throw std::runtime_error(std::string{"sender: "} + std::string{to_string(sender_or.error())});
  auto& sender = *sender_or;
  transfer::TemplateReceiver receiver;
  const MonoTime started = clock.now();
  std::optional<MonoTime> finished;
  const auto stop_when_done = [&] {  // the upload completed or failed: the run is over
    if (sender.state() != transfer::UploadState::InProgress && !finished) {
      finished = clock.now();
      loop.stop();
    }
  };

  // Ground: hand the sender's next message to the link only when the bulk queue is empty, so that
  // "sent" means on the wire (the sender's round-trip timing depends on it) and a retransmission
  // decided now is not stuck behind chunks queued earlier.
  const auto pump = [&] {
    while (uplink.limiter().queued_bytes(link::Priority::bulk) == 0) {
      auto m = sender.next(clock.now());
      if (!m) break;
      std::visit([&](const auto& message) { (void)uplink.send(kGcsComponent, message, link::Priority::bulk); }, *m);
    }
  };
  uplink.set_on_bulk_space(pump);
  loop.call_every(10ms, [&] { pump(); });
  if (run.chatter_period > 0ms) {
    loop.call_every(run.chatter_period, [&] { send_chatter(uplink, downlink); });
  }

  // Payload: receive, answer with ACKs on the command priority (they are small and unblock the sender).
  const auto send_ack = [&](const msg::SkytrackTemplateAck& ack) {
    (void)downlink.send(kCameraComponent, ack, link::Priority::command);
  };
  (void)loop.watch(payload->fd(), link::IoEvents::readable, [&](link::IoEvents) {
    at_payload.drain(*payload, [&](const protocol::Frame& f) {
      if (auto ack = receive(receiver, f, run.image, clock.now(), out)) send_ack(*ack);
    });
  });
  loop.call_every(50ms, [&] {
    if (auto ack = receiver.poll(clock.now())) send_ack(*ack);
  });

  (void)loop.watch(ground->fd(), link::IoEvents::readable, [&](link::IoEvents) {
    at_ground.drain(*ground, [&](const protocol::Frame& f) {
      if (auto a = f.as<msg::SkytrackTemplateAck>()) sender.on_ack(*a, clock.now());
      stop_when_done();
    });
    pump();
  });
  loop.call_every(100ms, stop_when_done);
  pump();
  loop.run_for(run.limit);

  out.state = sender.state();
  out.seconds = seconds_between(started, finished.value_or(clock.now()));
  out.progress = sender.progress();
  count_refusals(ends, out);
  link_process.stop();
  out.link_output = link_process.stdout_text() + link_process.stderr_text();
  return out;
}

}  // namespace skytrack::test
