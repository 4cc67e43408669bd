#include "skytrack/gcs/client/ground_link.hpp"

#include <array>

#include "skytrack/shared/udp.hpp"

namespace skytrack::gcs {

using namespace std::chrono_literals;

namespace {
constexpr auto kTickPeriod = 10ms;           // GroundStation housekeeping; the setpoint streamer needs <= 1/rate
constexpr std::uint8_t kUplinkSigningLinkId = 1;
}  // namespace

GroundLink::GroundLink(const GcsConfig& config, link::EventLoop& loop, GroundStation& station)
    : config_{config}, loop_{loop}, station_{station} {}

GroundLink::~GroundLink() {
  loop_.cancel(tick_timer_);
  loop_.cancel(bulk_timer_);
  if (down_) loop_.unwatch(down_->transport().fd());
  if (up_) loop_.unwatch(up_->transport().fd());
  station_.set_sink({});
}

expected<std::unique_ptr<GroundLink>, std::string> GroundLink::open(const GcsConfig& config, link::EventLoop& loop,
                                                                    GroundStation& station) {
  auto self = std::unique_ptr<GroundLink>(new GroundLink(config, loop, station));
  auto down_spec = link::parse_endpoint(config.links.downlink);
  if (!down_spec) return unexpected("downlink: " + down_spec.error().message);
  auto up_spec = link::parse_endpoint(config.links.uplink);
  if (!up_spec) return unexpected("uplink: " + up_spec.error().message);
  auto down = link::open_endpoint(*down_spec);
  if (!down) return unexpected("downlink " + config.links.downlink + ": " + down.error().message());
  self->down_.emplace(std::move(*down));
  auto up = link::open_endpoint(*up_spec);
  if (!up) return unexpected("uplink " + config.links.uplink + ": " + up.error().message());
  self->up_.emplace(std::move(*up));

  std::optional<protocol::SigningKey> key;
  if (!config.signing.key_file.empty()) {
    auto loaded = protocol::SigningKey::load(config.signing.key_file);
    if (!loaded) {
      return unexpected("signing key " + config.signing.key_file + ": " + std::string{protocol::to_string(loaded.error())});
    }
    key = *loaded;
  }
  const std::filesystem::path state =
      !config.signing.state_file.empty() ? config.signing.state_file : config.signing.key_file + ".gcs-state";
  if (key && config.signing.sign_uplink) {
    auto signer = protocol::Signer::create(*key, kUplinkSigningLinkId, loop.clock(), state);
    if (!signer) {
      return unexpected("signing state " + protocol::describe(signer.error(), state));
    }
    self->signer_.emplace(std::move(*signer));
  }
  // The key checks what we receive even when we do not sign (--no-sign).
  self->check_ = std::make_unique<ReceiveCheck>(key, config.signing.downlink_require_signed, loop.clock(),
                                                self->signer_ ? &*self->signer_ : nullptr);
  if (key) {  // a restarted ground station must not take a replay of what it received before
    auto kept = protocol::ReplayState::open(
        state, {{"downlink", self->check_->verifier(ReceivePath::downlink)},
                {"return", self->check_->verifier(ReceivePath::uplink_return)}},
        loop);
    if (!kept) return unexpected("signing replay state: " + kept.error());
    self->replay_state_ = std::move(*kept);
  }
  // The pass-through's budget by class, whatever carries the bytes to it (a datagram to skytrack-link
  // or the autopilot's ground station ends on the aircraft's UART all the same).
  const link::RateLimiterConfig rl = station.budget().limiter();
  self->sender_ = std::make_unique<protocol::PacedSender>(loop, self->up_->transport(), rl, config.identity.system_id,
                                                          self->signer_ ? &*self->signer_ : nullptr);
  GroundLink* raw = self.get();
  self->sender_->set_on_error([raw](const link::LinkError& e) {
    if (!raw->send_error_reported_) raw->station_.event("uplink send failed: " + e.message());
    raw->send_error_reported_ = true;
  });
  self->sender_->set_on_sent([raw](std::span<const std::uint8_t> frame, link::Priority) {
    if (raw->tap_) raw->tap_(frame, true);
  });
  self->sender_->set_on_bulk_space([raw] { raw->pump_bulk(); });

  auto watch = [&](link::Transport& t, protocol::PeerStreamParser& parser, ReceivePath path, bool& reported,
                   const char* name) -> expected<void, std::string> {
    auto r = loop.watch(t.fd(), link::IoEvents::readable, [raw, &t, &parser, path, &reported, name](link::IoEvents) {
      raw->on_readable(t, parser, path, reported, name);
    });
    if (!r) return unexpected(std::string{name} + ": " + r.error().message());
    return {};
  };
  if (auto r = watch(self->down_->transport(), self->down_parser_, ReceivePath::downlink, self->down_error_reported_,
                     "downlink");
      !r) {
    return unexpected(r.error());
  }
  if (auto r = watch(self->up_->transport(), self->up_parser_, ReceivePath::uplink_return, self->up_error_reported_,
                     "uplink");
      !r) {
    return unexpected(r.error());
  }
  station.set_sink([raw](const protocol::Message& m, link::Priority p) { raw->send(m, p); });
  self->tick_timer_ = loop.call_every(kTickPeriod, [raw] { raw->every_tick(); });
  return self;
}

std::string GroundLink::describe() const {
  std::string rx = "received frames not verified (no key)";
  if (check_->verifying()) {
    rx = check_->require_signed() ? "received frames verified, unsigned refused"
                                  : "received frames verified, unsigned accepted";
  }
  return "downlink " + down_->transport().describe() + ", uplink " + up_->transport().describe() +
         (signer_ ? " (signed)" : " (unsigned)") + "; " + rx;
}

std::optional<std::uint16_t> GroundLink::downlink_port() const {
  if (const auto* udp = dynamic_cast<const link::UdpTransport*>(&down_->transport())) return udp->local_address().port;
  return std::nullopt;
}

void GroundLink::on_readable(link::Transport& t, protocol::PeerStreamParser& parser, ReceivePath path,
                             bool& error_reported, const char* name) {
  std::array<std::uint8_t, 65536> buf;
  for (int i = 0; i < 64; ++i) {  // bounded: one busy link cannot starve the loop
    auto n = t.read(buf);
    if (!n) {
      if (!error_reported) station_.event(std::string{name} + " read failed: " + n.error().message());
      error_reported = true;
      if (n.error().code == link::LinkErrc::closed) loop_.unwatch(t.fd());
      return;
    }
    if (*n == 0) return;
    error_reported = false;
    bool authenticated = false;
    const bool from_peer = t.source_is_peer();
    parser.feed(std::span<const std::uint8_t>{buf.data(), *n}, from_peer, [&](const protocol::Frame& f) {
      if (!check_->check(path, f)) return;  // counted by the check; shown through note_rx_signing
      if (!authenticated) (void)t.adopt_source();  // a udpin link answers only whoever passed the check
      authenticated = true;
      if (tap_) tap_(f.raw_bytes(), false);
      if (auto m = f.decode()) station_.on_message(*m, f.sysid, f.compid);
    });
    if (!authenticated && !from_peer) ++datagrams_from_strangers_;
  }
}

void GroundLink::send(const protocol::Message& m, link::Priority p) {
  if (!sender_->send(config_.identity.component_id, m, p)) ++send_refused_;
}

void GroundLink::pump_bulk() {
  const auto p = priority_of(UplinkClass::selection);
  while (sender_->can_accept(p)) {
    auto m = station_.next_bulk();
    if (!m) break;
    send(*m, p);
  }
}

void GroundLink::every_tick() {
  const auto& d = down_parser_.stats();
  const auto& u = up_parser_.stats();
  station_.note_link_counters(d.good + u.good, d.lost + u.lost, d.bad_crc + u.bad_crc, sender_->frames_sent(),
                              send_refused_ + sender_->limiter().stats().dropped_oldest[link::index(link::Priority::setpoint)], signer_.has_value());
  station_.note_rx_signing(check_->verifying(), check_->require_signed(), check_->stats());
  ClassMeter::Counts sent{};
  for (std::size_t c = 0; c < kUplinkClassCount; ++c) {
    sent[c] = sender_->limiter().stats().sent_bytes[link::index(priority_of(static_cast<UplinkClass>(c)))];
  }
  station_.note_uplink_sent(sent);
  station_.tick();
  pump_bulk();
}

}  // namespace skytrack::gcs
