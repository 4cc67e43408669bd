#include "upload_harness.hpp"

#include <csignal>
#include <optional>
#include <random>

#include "skytrack/protocol/frame.hpp"
#include "skytrack/protocol/messages.hpp"
#include "skytrack/protocol/parser.hpp"
#include "skytrack/protocol/signing.hpp"
#include "skytrack/shared/event_loop.hpp"
#include "skytrack/shared/link_sender.hpp"
#include "skytrack/shared/udp.hpp"
#include "skytrack/test/paths.hpp"
#include "skytrack/test/ports.hpp"
#include "skytrack/test/process.hpp"

namespace skytrack::test {
namespace {

using namespace std::chrono_literals;
namespace msg = protocol::msg;

constexpr std::uint8_t kGcsSystem = 255;
constexpr std::uint8_t kGcsComponent = 190;
constexpr std::uint8_t kPayloadSystem = 1;
constexpr std::uint8_t kCameraComponent = 100;

std::unique_ptr<link::UdpTransport> udp(std::uint16_t local_port, std::optional<std::uint16_t> remote_port) {
  link::UdpOptions o;
  o.bind = link::UdpAddress{0x7F000001, local_port};
  if (remote_port) o.remote = link::UdpAddress{0x7F000001, *remote_port};
  auto t = link::UdpTransport::open(o);
  if (!t) throw std::runtime_error("udp open: " + t.error().message());
  return std::move(*t);
}

// Reads every datagram waiting on `t` into the parser and hands out verified frames.
template <typename F>
void drain(link::Transport& t, protocol::StreamParser& parser, protocol::Verifier& verifier, F&& on_frame) {
  std::array<std::uint8_t, 2048> buf{};
  for (;;) {
    auto n = t.read(buf);
    if (!n || *n == 0) return;
    parser.feed(std::span{buf.data(), *n}, [&](const protocol::Frame& f) {
      if (verifier.check(f)) on_frame(f);
    });
  }
}

}  // namespace

transfer::TemplateImage textured_patch(std::uint16_t width, std::uint16_t height, std::uint32_t seed) {
  transfer::TemplateImage img{width, height, transfer::PixelFormat::Grey8,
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

  std::vector<std::string> argv{program("skytrack-link").string(),
                                "--a", "udpin:127.0.0.1:" + std::to_string(link_a),
                                "--b", "udp:127.0.0.1:" + std::to_string(payload_port) + "@" + std::to_string(link_b),
                                "--seed", std::to_string(run.seed),
                                "--rate-bps", std::to_string(run.rate_bps)};
  argv.insert(argv.end(), run.link_flags.begin(), run.link_flags.end());
  Process link_process{"skytrack-link-" + std::to_string(run.seed), argv, run.work_dir};
  if (!link_process.wait_for_output("skytrack-link ready", 10s)) throw std::runtime_error("skytrack-link did not start: " + link_process.stderr_text());

  auto ground = udp(ground_port, link_a);
  auto payload = udp(payload_port, std::nullopt);  // replies go back to the link's B socket
  auto loop_or = link::EventLoop::create(clock);
  if (!loop_or) throw std::runtime_error("event loop: " + loop_or.error().message());
  auto& loop = **loop_or;

  const auto key = protocol::SigningKey::from_passphrase("skytrack loopback " + std::to_string(run.seed));
  auto ground_signer = protocol::Signer::create(key, 1, clock);
  auto payload_signer = protocol::Signer::create(key, 2, clock);
  if (!ground_signer || !payload_signer) throw std::runtime_error("signer");
  protocol::Encoder ground_enc{kGcsSystem, kGcsComponent, &*ground_signer};
  protocol::Encoder payload_enc{kPayloadSystem, kCameraComponent, &*payload_signer};
  protocol::Verifier payload_verifier{key, protocol::SigningPolicy::require_signed, clock};
  protocol::Verifier ground_verifier{key, protocol::SigningPolicy::require_signed, clock};
  protocol::StreamParser payload_parser;
  protocol::StreamParser ground_parser;

  link::RateLimiterConfig rl;
  rl.bits_per_second = run.rate_bps;
  link::RateLimitedSender uplink{loop, *ground, rl};
  link::RateLimitedSender downlink{loop, *payload, rl};

  UploadOutcome out;
  auto sender_or = transfer::make_sender(run.image, 1, transfer::SenderConfig{}, clock.now());
  if (!sender_or) throw std::runtime_error(std::string{"sender: "} + std::string{to_string(sender_or.error())});
  auto& sender = *sender_or;
  transfer::TemplateReceiver receiver;
  const MonoTime started = clock.now();
  std::optional<MonoTime> finished;

  // Ground: hand the sender's next message to the link only when the bulk queue is empty, so that
  // "sent" means on the wire (the sender's round-trip timing depends on it) and a retransmission
  // decided now is not stuck behind chunks queued earlier.
  const auto pump = [&] {
    while (uplink.limiter().queued_bytes(link::Priority::bulk) == 0) {
      auto m = sender.next(clock.now());
      if (!m) break;
      const auto frame = std::visit([&](const auto& message) { return ground_enc.encode(message); }, *m);
      out.wire_bytes_sent += frame.size;
      (void)uplink.send(link::Priority::bulk, frame.span());
    }
  };
  uplink.set_on_bulk_space(pump);
  loop.call_every(10ms, [&] { pump(); });

  // Payload: receive, answer with ACKs on the command priority (they are small and unblock the sender).
  const auto send_ack = [&](const msg::SkytrackTemplateAck& ack) {
    const auto frame = payload_enc.encode(ack);
    (void)downlink.send(link::Priority::command, frame.span());
  };
  (void)loop.watch(payload->fd(), link::IoEvents::readable, [&](link::IoEvents) {
    drain(*payload, payload_parser, payload_verifier, [&](const protocol::Frame& f) {
      std::optional<msg::SkytrackTemplateAck> ack;
      if (auto b = f.as<msg::SkytrackTemplateBegin>()) ack = receiver.on_begin(*b, f.sysid, f.compid, clock.now());
      if (auto c = f.as<msg::SkytrackTemplateChunk>()) ack = receiver.on_chunk(*c, clock.now());
      if (auto done = receiver.take_completed()) {
        out.byte_identical = done->bytes == run.image.bytes && done->width == run.image.width;
        ack = receiver.finish(1 /* SKYTRACK_TRANSFER_STATUS_COMPLETE */);
      }
      if (ack) send_ack(*ack);
    });
  });
  loop.call_every(50ms, [&] {
    if (auto ack = receiver.poll(clock.now())) send_ack(*ack);
  });

  (void)loop.watch(ground->fd(), link::IoEvents::readable, [&](link::IoEvents) {
    drain(*ground, ground_parser, ground_verifier, [&](const protocol::Frame& f) {
      if (auto a = f.as<msg::SkytrackTemplateAck>()) sender.on_ack(*a, clock.now());
      if (sender.state() != transfer::UploadState::InProgress && !finished) {
        finished = clock.now();
        loop.stop();
      }
    });
    pump();
  });
  loop.call_every(100ms, [&] {
    if (sender.state() != transfer::UploadState::InProgress && !finished) {
      finished = clock.now();
      loop.stop();
    }
  });
  pump();
  loop.run_for(run.limit);

  out.state = sender.state();
  out.seconds = seconds_between(started, finished.value_or(clock.now()));
  out.progress = sender.progress();
  out.frames_rejected = payload_verifier.stats().rejected() + payload_parser.stats().bad_crc;
  link_process.stop();
  out.link_output = link_process.stdout_text() + link_process.stderr_text();
  return out;
}

}  // namespace skytrack::test
