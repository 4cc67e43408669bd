#include <skytrack/payload/ground_link.hpp>

#include <algorithm>
#include <cstdio>

namespace skytrack::payload {
namespace {

using namespace std::chrono_literals;
constexpr auto kTickPeriod = 10ms;  // the station's streams, watchdog and timeouts

}  // namespace

GroundLink::GroundLink(GroundLinkSettings settings, link::EventLoop& loop, link::Transport& uplink,
                       link::Transport& downlink, PayloadStation& station, std::optional<protocol::SigningKey> key,
                       protocol::Signer* uplink_signer, protocol::Signer* downlink_signer)
    : settings_{std::move(settings)},
      loop_{loop},
      transports_{&uplink, &downlink},
      station_{station},
      have_key_{key.has_value()} {
  const auto policy =
      settings_.signing_required ? protocol::SigningPolicy::require_signed : protocol::SigningPolicy::accept_unsigned;
  if (key) {
    for (auto& v : verifiers_) v = std::make_unique<protocol::Verifier>(*key, policy, loop_.clock());
    verifiers_[index(LinkId::uplink)]->adopt_into(uplink_signer);
    verifiers_[index(LinkId::downlink)]->adopt_into(downlink_signer);
  }
  const auto& id = settings_.station.identity;
  downlink_encoders_[0] = std::make_unique<protocol::Encoder>(id.system_id, id.camera_component, downlink_signer);
  downlink_encoders_[1] = std::make_unique<protocol::Encoder>(id.system_id, id.gimbal_component, downlink_signer);
  link::RateLimiterConfig rl;
  rl.bits_per_second = settings_.uplink_bits_per_second;
  rl.bits_per_byte = 10;
  rl.command_queue_frames = 128;
  uplink_sender_ = std::make_unique<protocol::PacedSender>(loop_, uplink, rl, id.system_id, uplink_signer);
  uplink_sender_->set_on_error([this](const link::LinkError&) { ++counters_[index(LinkId::uplink)].tx_errors; });
  uplink_sender_->set_on_sent([this](std::span<const std::uint8_t> frame, link::Priority) {
    counters_[index(LinkId::uplink)].tx_bytes += frame.size();
  });
  station_.set_sink([this](LinkId l, Component from, const protocol::Message& m, link::Priority p) { send(l, from, m, p); });
  station_.set_link_stats([this](LinkId l) { return link_stats(l); });
}

GroundLink::~GroundLink() {
  station_.set_sink({});
  station_.set_link_stats({});
  if (!started_) return;
  for (auto* t : transports_) loop_.unwatch(t->fd());
  loop_.cancel(tick_timer_);
}

expected<void, link::LinkError> GroundLink::start() {
  for (LinkId l : {LinkId::uplink, LinkId::downlink}) {
    auto ok = loop_.watch(transports_[index(l)]->fd(), link::IoEvents::readable,
                          [this, l](link::IoEvents) { on_readable(l); });
    if (!ok) return unexpected(ok.error());
  }
  tick_timer_ = loop_.call_every(kTickPeriod, [this] { station_.tick(); });
  started_ = true;
  return {};
}

// ---------------------------------------------------------------- receiving

void GroundLink::on_readable(LinkId link) {
  auto& t = *transports_[index(link)];
  auto& c = counters_[index(link)];
  std::array<std::uint8_t, 4096> buf{};
  for (int i = 0; i < 64; ++i) {  // bounded: other fds get their turn
    auto n = t.read(buf);
    if (!n || *n == 0) break;
    c.rx_bytes += *n;
    bool authenticated = false;
    const bool from_peer = t.source_is_peer();
    parsers_[index(link)].feed({buf.data(), *n}, from_peer, [&](const protocol::Frame& f) {
      ++c.rx_frames;
      if (!passes_signing(f, link)) return;
      // Answers follow only a sender whose frame passed (before handling it: the answer goes there).
      if (!authenticated) (void)t.adopt_source();
      authenticated = true;
      if (auto m = f.decode()) station_.on_message(*m, ReplyTo{link, f.sysid, f.compid});
    });
    if (!authenticated && !from_peer) ++c.rx_from_strangers;
  }
}

bool GroundLink::passes_signing(const protocol::Frame& frame, LinkId link) {
  auto& c = counters_[index(link)];
  if (!have_key_) {
    if (settings_.signing_required) {
      ++c.refused_no_key;
      return false;
    }
    ++c.accepted_unsigned;
    return true;
  }
  return verifiers_[index(link)]->check(frame).has_value();  // the Verifier counts why it refused
}

std::uint64_t GroundLink::accepted(LinkId link) const {
  const auto& v = verifiers_[index(link)];
  const auto& c = counters_[index(link)];
  return c.accepted_unsigned + (v ? v->stats().accepted_signed + v->stats().accepted_unsigned : 0);
}

std::uint64_t GroundLink::refused(LinkId link) const {
  const auto& v = verifiers_[index(link)];
  return counters_[index(link)].refused_no_key + (v ? v->stats().rejected() : 0);
}

// ---------------------------------------------------------------- sending

void GroundLink::send(LinkId link, Component from, const protocol::Message& message, link::Priority priority) {
  const auto& id = settings_.station.identity;
  if (link == LinkId::uplink) {
    // Stamped (sequence number, signature) as it leaves the rate limiter; tx_bytes counted then.
    (void)uplink_sender_->send(from == Component::camera ? id.camera_component : id.gimbal_component, message,
                               priority);
    return;
  }
  const auto frame = downlink_encoders_[from == Component::camera ? 0 : 1]->encode(message);
  auto& c = counters_[index(link)];
  auto n = transports_[index(link)]->write(frame.span());
  if (n) {
    c.tx_bytes += *n;
  } else if (n.error().code != link::LinkErrc::no_peer) {
    ++c.tx_errors;
  }
}

protocol::msg::SkytrackLinkStats GroundLink::link_stats(LinkId l) const {
  const auto& c = counters_[index(l)];
  const auto& ps = parsers_[index(l)].stats();
  protocol::msg::SkytrackLinkStats m;
  m.rx_bytes = static_cast<std::uint32_t>(c.rx_bytes);
  m.rx_good = static_cast<std::uint32_t>(accepted(l));
  m.rx_lost = static_cast<std::uint32_t>(ps.lost);
  m.rx_bad_crc = static_cast<std::uint32_t>(ps.bad_crc);
  m.rx_rejected = static_cast<std::uint32_t>(refused(l));
  m.tx_bytes = static_cast<std::uint32_t>(c.tx_bytes);
  if (l == LinkId::uplink) {
    const auto& st = uplink_sender_->limiter().stats();
    std::uint64_t dropped = 0;
    std::size_t queued = 0;
    for (std::size_t p = 0; p < link::kPriorityCount; ++p) {
      dropped += st.refused[p] + st.dropped_oldest[p];
      queued += uplink_sender_->limiter().queued_bytes(static_cast<link::Priority>(p));
    }
    m.tx_dropped = static_cast<std::uint32_t>(dropped);
    m.tx_queue_bytes = static_cast<std::uint16_t>(std::min<std::size_t>(queued, 65535));
  }
  return m;
}

std::string GroundLink::describe_counters() const {
  std::string out;
  for (LinkId l : {LinkId::uplink, LinkId::downlink}) {
    const auto& c = counters_[index(l)];
    const auto& v = verifiers_[index(l)];
    const protocol::VerifierStats s = v ? v->stats() : protocol::VerifierStats{};
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "%s: rx %llu B, %llu frames, %llu accepted, refused %llu (unsigned %llu, bad signature %llu, "
                  "replay %llu, too old %llu, no key %llu), %llu datagrams from strangers, tx %llu B",
                  l == LinkId::uplink ? "uplink" : "downlink", static_cast<unsigned long long>(c.rx_bytes),
                  static_cast<unsigned long long>(c.rx_frames), static_cast<unsigned long long>(accepted(l)),
                  static_cast<unsigned long long>(refused(l)), static_cast<unsigned long long>(s.unsigned_frame),
                  static_cast<unsigned long long>(s.bad_signature), static_cast<unsigned long long>(s.replay),
                  static_cast<unsigned long long>(s.too_old + s.too_many_streams),
                  static_cast<unsigned long long>(c.refused_no_key),
                  static_cast<unsigned long long>(c.rx_from_strangers), static_cast<unsigned long long>(c.tx_bytes));
    if (!out.empty()) out += "; ";
    out += buf;
  }
  return out;
}

}  // namespace skytrack::payload
