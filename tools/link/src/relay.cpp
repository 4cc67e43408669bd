#include "skytrack/linkemu/relay.hpp"


namespace skytrack::link::emu {
namespace {
constexpr std::size_t kReadBytes = 65536;
constexpr int kReadsPerWakeup = 64;  // then let the other side and the timers have a turn
constexpr auto kBlockedRetry = std::chrono::milliseconds{1};
}  // namespace

std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

Relay::Relay(EventLoop& loop, Transport& a, Transport& b, const EmulatorConfig& config, std::uint64_t seed,
             std::shared_ptr<spdlog::logger> log, Gates gates)
    : loop_{loop},
      log_{std::move(log)},
      paths_{Path{"a_to_b", a, b, Direction{config.a_to_b, config.framing, derive_seed(seed, 0), loop.now()}, {}, 0, {},
                  std::move(gates.a), 0},
             Path{"b_to_a", b, a, Direction{config.b_to_a, config.framing, derive_seed(seed, 1), loop.now()}, {}, 0, {},
                  std::move(gates.b), 0}} {
  const auto timeout = std::chrono::nanoseconds{static_cast<std::int64_t>(config.frame_timeout_ms * 1e6)};
  for (auto& p : paths_) p.direction.set_frame_timeout(timeout);
}

Relay::~Relay() {
  for (auto& p : paths_) {
    loop_.cancel(p.timer);
    loop_.unwatch(p.in.fd());
  }
}

expected<void, LinkError> Relay::start() {
  for (auto& p : paths_) {
    Path* path = &p;
    auto watched = loop_.watch(p.in.fd(), IoEvents::readable, [this, path](IoEvents) { on_readable(*path); });
    if (!watched) return watched;
  }
  return {};
}

void Relay::on_readable(Path& p) {
  if (read_buffer_.size() != kReadBytes) read_buffer_.resize(kReadBytes);
  for (int i = 0; i < kReadsPerWakeup; ++i) {
    auto n = p.in.read(read_buffer_);
    if (!n) {
      log_->error("{}: {}; stopping", p.name, n.error().message());
      failed_ = true;
      loop_.unwatch(p.in.fd());
      loop_.stop();
      return;
    }
    if (*n == 0) break;
    const std::span<const std::uint8_t> bytes{read_buffer_.data(), *n};
    if (!admit(p, bytes)) continue;
    p.direction.input(bytes, p.in.is_datagram(), loop_.now());
  }
  service(p);
}

bool Relay::admit(Path& p, std::span<const std::uint8_t> datagram) {
  if (!p.in.is_datagram()) return true;  // a stream has one peer
  const bool from_peer = p.in.source_is_peer();
  if (!p.gate || p.gate(datagram, from_peer)) {
    (void)p.in.adopt_source();  // no-op for a fixed destination
    return true;
  }
  if (from_peer) return true;
  ++p.strangers_dropped;
  return false;
}

bool Relay::flush_backlog(Path& p) {
  while (!p.backlog.empty()) {
    Pending& head = p.backlog.front();
    const auto& bytes = head.delivery.bytes;
    auto n = p.out.write(std::span<const std::uint8_t>{bytes.data() + head.offset, bytes.size() - head.offset});
    if (!n) {
      const DropReason reason = n.error().code == LinkErrc::no_peer ? DropReason::no_peer : DropReason::write_error;
      auto& warned = warned_[&p == &paths_[0] ? 0 : 1][static_cast<std::size_t>(reason)];
      if (!warned) {
        log_->warn("{}: {} (dropping; said once)", p.name, n.error().message());
        warned = true;
      }
      p.direction.output_dropped(head.delivery, reason);
    } else if (*n == 0 || head.offset + *n < bytes.size()) {
      head.offset += *n;
      return false;  // would block: retry later
    } else {
      p.direction.delivered(head.delivery);
    }
    p.backlog_bytes -= bytes.size();
    p.backlog.pop_front();
  }
  return true;
}

void Relay::write_out(Path& p, Delivery d) {
  if (p.backlog_bytes + d.bytes.size() > kBacklogLimitBytes) {
    p.direction.output_dropped(d, DropReason::output_blocked);
    return;
  }
  p.backlog_bytes += d.bytes.size();
  p.backlog.push_back(Pending{std::move(d), 0});
}

void Relay::service(Path& p) {
  const MonoTime now = loop_.now();
  flush_backlog(p);
  for (auto& d : p.direction.take_due(now)) write_out(p, std::move(d));
  const bool drained = flush_backlog(p);
  std::optional<MonoTime> next = p.direction.next_event();
  if (!drained) {
    const MonoTime retry = now + kBlockedRetry;
    if (!next || retry < *next) next = retry;
  }
  loop_.cancel(p.timer);
  p.timer = TimerId{};
  if (next) {
    Path* path = &p;
    p.timer = loop_.call_at(*next, [this, path] {
      path->timer = TimerId{};
      service(*path);
    });
  }
}

std::string Relay::counters_text() const {
  std::string text;
  for (const auto& p : paths_) {
    text += std::string{"counters "} + p.name + ": " + p.direction.counters().to_string() +
            " backlog_bytes=" + std::to_string(p.backlog_bytes) +
            " strangers_dropped=" + std::to_string(p.strangers_dropped) + "\n";
  }
  return text;
}

}  // namespace skytrack::link::emu
