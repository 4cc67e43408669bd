#include "skytrack/linkemu/fault_model.hpp"

#include <algorithm>
#include <cmath>

namespace skytrack::link::emu {
namespace {

void check_pct(FieldErrors& errors, const char* field, double value) {
  if (!(value >= 0.0 && value <= 100.0)) errors.push_back({field, "must be in [0, 100]"});
}

void check_non_negative(FieldErrors& errors, const char* field, double value) {
  if (!(value >= 0.0) || !std::isfinite(value)) errors.push_back({field, "must be a number >= 0"});
}

std::chrono::nanoseconds from_ms(double ms) {
  return std::chrono::nanoseconds{static_cast<std::int64_t>(std::llround(ms * 1e6))};
}

}  // namespace

// The names are string literals, so the view's data is NUL-terminated.
const char* to_string(Framing f) { return name_of(kFramingNames, f, "unknown").data(); }

const char* to_string(DropReason r) {
  switch (r) {
    case DropReason::outage: return "outage";
    case DropReason::random_loss: return "random_loss";
    case DropReason::burst_loss: return "burst_loss";
    case DropReason::queue_full: return "queue_full";
    case DropReason::output_blocked: return "output_blocked";
    case DropReason::no_peer: return "no_peer";
    case DropReason::write_error: return "write_error";
  }
  return "unknown";
}

FieldErrors BurstLossConfig::validate() const {
  FieldErrors errors;
  check_pct(errors, "good_to_bad_pct", good_to_bad_pct);
  check_pct(errors, "bad_to_good_pct", bad_to_good_pct);
  check_pct(errors, "loss_in_bad_pct", loss_in_bad_pct);
  check_pct(errors, "loss_in_good_pct", loss_in_good_pct);
  if (enabled() && bad_to_good_pct <= 0.0) errors.push_back({"bad_to_good_pct", "must be > 0 when bursts are on (else the link never recovers)"});
  return errors;
}

FieldErrors LossConfig::validate() const {
  FieldErrors errors;
  check_pct(errors, "random_pct", random_pct);
  append_prefixed(errors, "burst", burst.validate());
  return errors;
}

FieldErrors DirectionConfig::validate() const {
  FieldErrors errors;
  check_non_negative(errors, "rate_bps", rate_bps);
  if (bits_per_byte < 8 || bits_per_byte > 12) errors.push_back({"bits_per_byte", "must be in [8, 12]"});
  check_non_negative(errors, "latency_ms", latency_ms);
  check_non_negative(errors, "jitter_ms", jitter_ms);
  append_prefixed(errors, "loss", loss.validate());
  check_pct(errors, "duplicate_pct", duplicate_pct);
  check_pct(errors, "reorder_pct", reorder_pct);
  check_non_negative(errors, "reorder_max_hold_ms", reorder_max_hold_ms);
  check_pct(errors, "corrupt_pct", corrupt_pct);
  check_pct(errors, "insert_pct", insert_pct);
  for (std::size_t i = 0; i < outages.size(); ++i) {
    const std::string at = "outages[" + std::to_string(i) + "]";
    if (!(outages[i].start_s >= 0.0)) errors.push_back({at + ".start_s", "must be >= 0"});
    if (!(outages[i].end_s > outages[i].start_s)) errors.push_back({at + ".end_s", "must be after start_s"});
  }
  if (mtu_bytes != 0 && mtu_bytes < 16) errors.push_back({"mtu_bytes", "must be 0 (off) or >= 16"});
  check_non_negative(errors, "poll_interval_ms", poll_interval_ms);
  if (queue_limit_bytes < 280) errors.push_back({"queue_limit_bytes", "must be >= 280 (one MAVLink 2 frame)"});
  return errors;
}

bool DirectionConfig::transparent() const {
  return rate_bps == 0.0 && latency_ms == 0.0 && jitter_ms == 0.0 && loss.random_pct == 0.0 &&
         !loss.burst.enabled() && duplicate_pct == 0.0 && reorder_pct == 0.0 && corrupt_pct == 0.0 && insert_pct == 0.0 &&
         outages.empty() && poll_interval_ms == 0.0;
}

std::uint64_t DirectionCounters::dropped_total() const {
  std::uint64_t total = 0;
  for (const auto n : dropped_units) total += n;
  return total;
}

std::string DirectionCounters::to_string() const {
  std::string s = "bytes_in=" + std::to_string(bytes_in) + " units_in=" + std::to_string(units_in) +
                  " frames_in=" + std::to_string(frames_in) + " delivered_bytes=" + std::to_string(bytes_delivered) +
                  " delivered_units=" + std::to_string(units_delivered) +
                  " delivered_frames=" + std::to_string(frames_delivered) + " dropped=" + std::to_string(dropped_total());
  for (std::size_t i = 0; i < kDropReasonCount; ++i) {
    s += std::string{" dropped_"} + emu::to_string(static_cast<DropReason>(i)) + "=" + std::to_string(dropped_units[i]);
  }
  s += " duplicated=" + std::to_string(duplicated) + " reordered=" + std::to_string(reordered) +
       " corrupted=" + std::to_string(corrupted) + " inserted=" + std::to_string(inserted) +
       " lost_bytes=" + std::to_string(lost_bytes) + " damaged_frames=" + std::to_string(damaged_frames) +
       " queued_units=" + std::to_string(queued_units) +
       " queued_bytes=" + std::to_string(queued_bytes) + " queue_high_water_bytes=" + std::to_string(queue_high_water_bytes) +
       " line_wait_max_ms=" + std::to_string(line_wait_max_us / 1000);
  return s;
}

Direction::Direction(const DirectionConfig& config, Framing framing, std::uint64_t seed, MonoTime start)
    : config_{config}, framing_{framing}, start_{start}, dice_{seed}, link_free_at_{start}, last_due_{start} {}

MonoTime Direction::after_start(double seconds) const {
  return start_ + std::chrono::nanoseconds{static_cast<std::int64_t>(std::llround(seconds * 1e9))};
}

bool Direction::in_outage(MonoTime from, MonoTime to) const {
  for (const auto& o : config_.outages) {
    const MonoTime s = after_start(o.start_s);
    const MonoTime e = after_start(o.end_s);
    if (from < e && to >= s) return true;
  }
  return false;
}

void Direction::input(std::span<const std::uint8_t> bytes, bool datagram, MonoTime now) {
  advance(now);
  std::vector<Chunk> chunks;
  if (framing_ == Framing::raw) {
    chunks.push_back(Chunk{{bytes.begin(), bytes.end()}, false});
  } else {
    const bool was_holding = scanner_.held_bytes() > 0;
    scanner_.feed(bytes, chunks);
    if (datagram) scanner_.flush(chunks);
    if (!was_holding && scanner_.held_bytes() > 0) held_since_ = now;
  }
  for (auto& c : chunks) {
    if (c.bytes.empty()) continue;
    if (framing_ == Framing::bytes) {
      admit_bytes(std::move(c), now);
    } else {
      admit(std::move(c), now);
    }
  }
}

void Direction::advance(MonoTime now) {
  if (scanner_.held_bytes() > 0 && now - held_since_ >= frame_timeout_) {
    std::vector<Chunk> chunks;
    scanner_.flush(chunks);
    for (auto& c : chunks) {
      if (framing_ == Framing::bytes) {
        admit_bytes(std::move(c), now);
      } else {
        admit(std::move(c), now);
      }
    }
  }
  if (reorder_held_ && now >= reorder_held_->release) {
    Chunk c = std::move(reorder_held_->chunk);
    reorder_held_.reset();
    schedule(std::move(c), now);
  }
}

void Direction::drop(const Chunk& chunk, DropReason reason) {
  const auto i = static_cast<std::size_t>(reason);
  ++counters_.dropped_units[i];
  counters_.dropped_bytes[i] += chunk.bytes.size();
  counters_.lost_bytes += chunk.bytes.size();
}

void Direction::admit(Chunk chunk, MonoTime now) {
  counters_.bytes_in += chunk.bytes.size();
  ++counters_.units_in;
  if (chunk.is_frame) ++counters_.frames_in;

  if (in_outage(now, now)) return drop(chunk, DropReason::outage);
  // The burst state moves once per unit whether or not the unit is lost to random loss, so that the
  // two processes stay independent.
  bool burst_lost = false;
  if (config_.loss.burst.enabled()) {
    burst_bad_ = burst_bad_ ? !dice_.chance(config_.loss.burst.bad_to_good_pct) : dice_.chance(config_.loss.burst.good_to_bad_pct);
    burst_lost = dice_.chance(burst_bad_ ? config_.loss.burst.loss_in_bad_pct : config_.loss.burst.loss_in_good_pct);
  }
  if (dice_.chance(config_.loss.random_pct)) return drop(chunk, DropReason::random_loss);
  if (burst_lost) return drop(chunk, DropReason::burst_loss);

  if (dice_.chance(config_.corrupt_pct)) {
    const auto at = static_cast<std::size_t>(dice_.uniform() * static_cast<double>(chunk.bytes.size()));
    const auto flip = static_cast<std::uint8_t>(1 + static_cast<unsigned>(dice_.uniform() * 255.0));  // never 0
    chunk.bytes[std::min(at, chunk.bytes.size() - 1)] ^= flip;
    ++counters_.corrupted;
  }
  const bool duplicate = dice_.chance(config_.duplicate_pct);

  if (reorder_held_) {
    // This unit overtakes the held one, which follows right after it.
    Held held = std::move(*reorder_held_);
    reorder_held_.reset();
    if (duplicate) {
      ++counters_.duplicated;
      schedule(chunk, now);
    }
    schedule(std::move(chunk), now);
    ++counters_.reordered;
    schedule(std::move(held.chunk), now);
    return;
  }
  if (duplicate) {
    ++counters_.duplicated;
    schedule(chunk, now);
  }
  if (dice_.chance(config_.reorder_pct)) {
    reorder_held_ = Held{std::move(chunk), now + from_ms(config_.reorder_max_hold_ms)};
    return;
  }
  schedule(std::move(chunk), now);
}

void Direction::schedule(Chunk chunk, MonoTime now) {
  const std::size_t n = chunk.bytes.size();
  if (counters_.queued_bytes + n > config_.queue_limit_bytes) return drop(chunk, DropReason::queue_full);
  const MonoTime tx_start = std::max(now, link_free_at_);
  const auto waited_us = std::chrono::duration_cast<std::chrono::microseconds>(tx_start - now).count();
  counters_.line_wait_max_us = std::max(counters_.line_wait_max_us, static_cast<std::uint64_t>(waited_us));
  MonoTime tx_end = tx_start;
  if (config_.rate_bps > 0.0) {
    const double seconds = static_cast<double>(n) * config_.bits_per_byte / config_.rate_bps;
    tx_end += std::chrono::nanoseconds{static_cast<std::int64_t>(std::ceil(seconds * 1e9))};
  }
  link_free_at_ = tx_end;  // the line is busy even when the radio behind it is down
  if (in_outage(tx_start, tx_end)) return drop(chunk, DropReason::outage);

  MonoTime due = tx_end + from_ms(config_.latency_ms);
  if (config_.jitter_ms > 0.0) due += from_ms(dice_.uniform() * config_.jitter_ms);
  due = std::max(due, last_due_);  // jitter does not reorder
  if (config_.poll_interval_ms > 0.0) {
    const auto period = from_ms(config_.poll_interval_ms);
    const auto since = due - start_;
    const auto ticks = (since.count() + period.count() - 1) / period.count();
    due = start_ + period * ticks;
  }
  last_due_ = due;
  counters_.queued_bytes += n;
  ++counters_.queued_units;
  counters_.queue_high_water_bytes = std::max(counters_.queue_high_water_bytes, counters_.queued_bytes);
  in_flight_.push_back(InFlight{std::move(chunk.bytes), chunk.is_frame, due});
}

std::vector<Delivery> Direction::take_due(MonoTime now) {
  advance(now);
  std::vector<Delivery> out;
  const std::size_t mtu = config_.mtu_bytes;
  while (!in_flight_.empty() && in_flight_.front().due <= now) {
    InFlight unit = std::move(in_flight_.front());
    in_flight_.pop_front();
    counters_.queued_bytes -= unit.bytes.size();
    --counters_.queued_units;
    const std::uint64_t frames = unit.is_frame ? 1 : 0;
    if (mtu == 0) {
      out.push_back(Delivery{std::move(unit.bytes), 1, frames});
      continue;
    }
    if (!out.empty() && out.back().bytes.size() + unit.bytes.size() <= mtu) {
      out.back().bytes.insert(out.back().bytes.end(), unit.bytes.begin(), unit.bytes.end());
      out.back().units += 1;
      out.back().frames += frames;
      continue;
    }
    // A unit larger than the MTU is cut; its count goes with the first piece.
    for (std::size_t off = 0; off < unit.bytes.size(); off += mtu) {
      const std::size_t len = std::min(mtu, unit.bytes.size() - off);
      Delivery d{{unit.bytes.begin() + static_cast<std::ptrdiff_t>(off),
                  unit.bytes.begin() + static_cast<std::ptrdiff_t>(off + len)},
                 off == 0 ? 1U : 0U, off == 0 ? frames : 0U};
      out.push_back(std::move(d));
    }
  }
  return out;
}

void Direction::delivered(const Delivery& d) {
  counters_.bytes_delivered += d.bytes.size();
  counters_.units_delivered += d.units;
  counters_.frames_delivered += d.frames;
}

void Direction::output_dropped(const Delivery& d, DropReason reason) {
  const auto i = static_cast<std::size_t>(reason);
  counters_.dropped_units[i] += d.units;
  counters_.dropped_bytes[i] += d.bytes.size();
  counters_.lost_bytes += d.bytes.size();
}

std::optional<MonoTime> Direction::next_event() const {
  std::optional<MonoTime> next;
  auto consider = [&next](MonoTime t) {
    if (!next || t < *next) next = t;
  };
  if (!in_flight_.empty()) consider(in_flight_.front().due);
  if (reorder_held_) consider(reorder_held_->release);
  if (scanner_.held_bytes() > 0) consider(held_since_ + frame_timeout_);
  return next;
}

}  // namespace skytrack::link::emu
