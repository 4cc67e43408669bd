#pragma once
// A scripted ground station for the payload's loopback tests, built from the project's own real
// parts (UDP transport, MAVLink encoder, stream parser, signer): it listens where the payload's
// downlink goes and talks to the payload's uplink port, and remembers every frame it received.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include <skytrack/protocol/frame.hpp>
#include <skytrack/protocol/parser.hpp>
#include <skytrack/protocol/signing.hpp>
#include <skytrack/shared/clock.hpp>
#include <skytrack/shared/udp.hpp>
#include <skytrack/test/udp.hpp>

namespace skytrack::test {

struct Received {
  protocol::Frame frame;
  bool on_downlink = false;
  MonoTime at;
};

class MavPeer {
 public:
  // down_port: where the payload sends telemetry (we listen); up_port: the payload's uplink.
  MavPeer(std::uint16_t down_port, std::uint16_t up_port, std::optional<protocol::SigningKey> key)
      : clock_{}, up_port_{up_port} {
    down_ = loopback_udp(down_port);
    up_ = loopback_udp(0, up_port);
    if (key) {
      key_ = key;
      signer_.emplace(std::move(*protocol::Signer::create(*key, 1, clock_)));
    }
    encoder_ = std::make_unique<protocol::Encoder>(255, 190, signer_ ? &*signer_ : nullptr);
    plain_ = std::make_unique<protocol::Encoder>(255, 190, nullptr);
  }

  // Sends on the uplink, signed when the peer has a key (unless `unsigned_anyway`).
  template <class M>
  void send(const M& m, bool unsigned_anyway = false) {
    const auto f = unsigned_anyway ? plain_->encode(m) : encoder_->encode(m);
    (void)up_->write(f.span());
  }
  void send_raw(std::span<const std::uint8_t> bytes) { (void)up_->write(bytes); }

  // Reads whatever arrived on both sockets.
  void pump() {
    std::array<std::uint8_t, 4096> buf{};
    for (auto* t : {down_.get(), up_.get()}) {
      const bool down = t == down_.get();
      for (;;) {
        auto n = t->read(buf);
        if (!n || *n == 0) break;
        auto& parser = down ? down_parser_ : up_parser_;
        parser.feed({buf.data(), *n}, [&](const protocol::Frame& f) {
          received_.push_back({f, down, clock_.now()});
        });
      }
    }
  }

  // Waits (pumping) until `pred` holds for some frame received since `from`, or the timeout passes.
  std::optional<Received> wait_for(const std::function<bool(const Received&)>& pred,
                                   std::chrono::milliseconds timeout, std::size_t from = 0) {
    const auto end = clock_.now() + timeout;
    std::size_t i = from;
    for (;;) {
      pump();
      for (; i < received_.size(); ++i) {
        if (pred(received_[i])) return received_[i];
      }
      if (clock_.now() >= end) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds{5});
    }
  }
  template <class M>
  std::optional<M> wait_message(std::chrono::milliseconds timeout, const std::function<bool(const M&)>& pred = {},
                                std::size_t from = 0) {
    auto r = wait_for(
        [&](const Received& x) {
          auto m = x.frame.template as<M>();
          return m && (!pred || pred(*m));
        },
        timeout, from);
    if (!r) return std::nullopt;
    return r->frame.template as<M>();
  }
  // Pumps for `d` (keeps the sockets drained).
  void idle(std::chrono::milliseconds d) {
    const auto end = clock_.now() + d;
    while (clock_.now() < end) {
      pump();
      std::this_thread::sleep_for(std::chrono::milliseconds{5});
    }
  }

  [[nodiscard]] const std::vector<Received>& received() const { return received_; }
  [[nodiscard]] std::size_t mark() {
    pump();
    return received_.size();
  }

 private:
  SystemClock clock_;
  std::uint16_t up_port_;
  std::unique_ptr<link::UdpTransport> down_;
  std::unique_ptr<link::UdpTransport> up_;
  std::optional<protocol::SigningKey> key_;
  std::optional<protocol::Signer> signer_;
  std::unique_ptr<protocol::Encoder> encoder_;
  std::unique_ptr<protocol::Encoder> plain_;
  protocol::StreamParser down_parser_;
  protocol::StreamParser up_parser_;
  std::vector<Received> received_;
};

}  // namespace skytrack::test
