#include <skytrack/gimbal/faulhaber_driver.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>

#include "target_tracker.hpp"

namespace skytrack::gimbal {

using faulhaber::Command;
using faulhaber::ReplyKind;

namespace {
std::chrono::milliseconds ms(int v) { return std::chrono::milliseconds{v}; }
constexpr double kJumpSlackRad = 0.05;

bool same_text(std::string_view a, std::string_view b) {
  std::string x, y;
  for (const char c : a) if (c != ' ') x.push_back(static_cast<char>(std::toupper(static_cast<unsigned char>(c))));
  for (const char c : b) if (c != ' ') y.push_back(static_cast<char>(std::toupper(static_cast<unsigned char>(c))));
  return x == y;
}
}  // namespace

FaulhaberDriver::FaulhaberDriver(const GimbalConfig& config, std::unique_ptr<link::Transport> transport, MonoTime start)
    : cfg_{config.faulhaber},
      caps_{detail::capabilities_of(config, "faulhaber-serial")},
      transport_{std::move(transport)},
      next_cycle_{start} {
  axes_[index(Axis::pan)].cfg = cfg_.pan;
  axes_[index(Axis::tilt)].cfg = cfg_.tilt;
  for (auto& ax : axes_) ax.tracker = std::make_unique<detail::TargetTracker>();
}

FaulhaberDriver::~FaulhaberDriver() = default;

std::string FaulhaberDriver::name(const AxisCtl& ax) const {
  const Axis a = &ax == &axes_[0] ? Axis::pan : Axis::tilt;
  return std::string{to_string(a)} + " controller (node " + std::to_string(ax.cfg.node) + ")";
}

std::int32_t FaulhaberDriver::to_counts(const AxisCtl& ax, double rad) const {
  return detail::drive_counts(ax.cfg, rad, caps_.encoder_rad_per_count);
}

double FaulhaberDriver::to_rad(const AxisCtl& ax, std::int32_t counts) const {
  return detail::drive_angle_rad(ax.cfg, counts, caps_.encoder_rad_per_count);
}

expected<void, DriverError> FaulhaberDriver::command(const Setpoint& setpoint) {
  if (auto ok = check_setpoint(setpoint, caps_); !ok) return ok;
  bool any_lost = transport_error_.has_value();
  for (const Axis a : kAxes) {
    AxisCtl& ax = ctl(a);
    if (ax.state == State::lost) {
      any_lost = true;
      continue;
    }
    ax.tracker->command(setpoint[a]);
  }
  if (any_lost) return unexpected(DriverError::lost);
  return {};
}

void FaulhaberDriver::enqueue(Axis a, Command c, std::optional<std::int32_t> arg) {
  std::string wire = faulhaber::encode(ctl(a).cfg.node, c, arg);
  wire.pop_back();  // the CR
  queue_.push_back(Request{a, c, arg, std::move(wire)});
}

void FaulhaberDriver::plan_cycle(MonoTime now) {
  ++cycle_count_;
  const bool status_due = fault_notified_ || cycle_count_ % static_cast<std::uint64_t>(cfg_.status_every) == 1;
  fault_notified_ = false;
  for (const Axis a : kAxes) {
    AxisCtl& ax = ctl(a);
    switch (ax.state) {
      case State::lost:
        if (now >= ax.next_probe) {
          enqueue(a, Command::position);
          ax.next_probe = now + ms(cfg_.retry_ms);
        }
        break;
      case State::init:
        if (!ax.answer_mode_set) enqueue(a, Command::answer_mode, 2);
        enqueue(a, Command::enable);
        enqueue(a, Command::position);
        break;
      case State::ready: {
        std::optional<double> measured;
        if (ax.measured.counts) measured = ax.measured.angle_rad;
        // Queries first: they share a batch with the LA that follows (see send_next).
        enqueue(a, Command::position);
        if (status_due) {
          enqueue(a, Command::status);
          enqueue(a, Command::fault_status);
        }
        if (const auto target = ax.tracker->update(measured, now, caps_.limit(a))) {
          const std::int32_t counts = to_counts(ax, *target);
          if (!ax.sent_counts || *ax.sent_counts != counts) {
            enqueue(a, Command::load_absolute, counts);
            enqueue(a, Command::move);
          }
        }
        break;
      }
    }
  }
}

void FaulhaberDriver::on_success(AxisCtl& ax, MonoTime now) {
  (void)now;
  ax.consecutive_failures = 0;
  if (ax.state == State::lost) {
    ax.state = State::init;  // it may have been power-cycled: enable it again
    ax.answer_mode_set = false;
    ax.measured.at.reset();
    ax.sent_counts.reset();
    ax.tracker->reseed();
    ++ax.stats.recoveries;
  }
}

void FaulhaberDriver::on_failure(AxisCtl& ax, std::string why, MonoTime now) {
  ++ax.consecutive_failures;
  ax.last_failure = std::move(why);
  if (ax.state != State::lost && ax.consecutive_failures >= cfg_.lost_after_timeouts) {
    ax.state = State::lost;
    ax.next_probe = now + ms(cfg_.retry_ms);
    const Axis a = &ax == &axes_[0] ? Axis::pan : Axis::tilt;
    // Commands stop: drop everything still queued for this controller.
    std::erase_if(queue_, [a](const Request& r) { return r.axis == a; });
  }
}

void FaulhaberDriver::on_reply(const faulhaber::ReplyParser::Item& item, MonoTime now) {
  if (item && item->kind == ReplyKind::async) {
    if (item->text == "f") fault_notified_ = true;
    return;  // "p" (position notification) and input events carry nothing we track
  }
  if (in_flight_.empty()) {
    return;  // unsolicited line (late answer after a timeout): ignore, never mis-assign
  }
  const Request req = in_flight_.front();
  AxisCtl& ax = ctl(req.axis);
  if (!item) {
    ++ax.stats.garbage;
    in_flight_.pop_front();
    on_failure(ax, "garbage answer to " + req.wire + " (" + std::string{faulhaber::to_string(item.error())} + ")", now);
    return;
  }
  const faulhaber::Reply& r = *item;
  // The controller's echo of one of our commands (echoes may run ahead of the answers).
  for (const Request& f : in_flight_)
    if (same_text(r.text, f.wire)) return;
  in_flight_.pop_front();
  if (r.kind == ReplyKind::error) {
    ++ax.stats.error_answers;
    ax.last_error_answer = req.wire + ": " + r.text;
    on_success(ax, now);  // it answered: the line and the controller are alive
    if (req.cmd == Command::load_absolute) ax.sent_counts.reset();
    return;
  }
  if (faulhaber::is_query(req.cmd)) {
    on_query_answer(ax, req, r, now);
  } else {
    on_command_answer(ax, req, r, now);
  }
}

void FaulhaberDriver::on_command_answer(AxisCtl& ax, const Request& req, const faulhaber::Reply& r, MonoTime now) {
  if (r.kind != ReplyKind::ok) {
    ++ax.stats.garbage;
    on_failure(ax, "answer '" + r.text + "' to " + req.wire + " where OK was expected", now);
    return;
  }
  on_success(ax, now);
  ax.last_error_answer.clear();
  switch (req.cmd) {
    case Command::answer_mode: ax.answer_mode_set = true; break;
    case Command::enable:
      if (ax.state == State::init) ax.state = State::ready;
      ax.stats.enabled = true;
      break;
    case Command::load_absolute: ax.sent_counts = req.arg; break;
    case Command::move: ++ax.stats.moves; break;
    default: break;
  }
}

bool FaulhaberDriver::take_position(AxisCtl& ax, Axis axis, std::int32_t counts, MonoTime now) {
  const double angle = to_rad(ax, counts);
  // A jump no motor can make is a misassigned answer (e.g. a GST string), not a position.
  if (const auto& m = ax.measured; m.at) {
    const double dt = std::max(seconds_between(*m.at, now), 1e-3);
    if (std::abs(angle - m.angle_rad) > kJumpSlackRad + 3.0 * caps_.limit(axis).max_rate_rads * dt) return false;
  }
  ax.measured.take(counts, angle, now);
  ax.stats.position_counts = counts;
  return true;
}

void FaulhaberDriver::on_query_answer(AxisCtl& ax, const Request& req, const faulhaber::Reply& r, MonoTime now) {
  bool parsed = false;
  switch (req.cmd) {
    case Command::position:
      if (const auto v = faulhaber::parse_integer(r.text)) parsed = take_position(ax, req.axis, *v, now);
      break;
    case Command::status:
      if (const auto st = faulhaber::parse_status(r.text)) {
        parsed = true;
        if (!st->enabled && ax.state == State::ready) {
          ax.state = State::init;  // disabled behind our back (power cycle, overtemperature)
          ax.answer_mode_set = false;  // a power cycle also forgot ANSW2
          ax.measured.at.reset();
          ax.stats.enabled = false;
          ax.sent_counts.reset();
          ax.tracker->reseed();
        }
      }
      break;
    case Command::fault_status:
      if (const auto f = faulhaber::parse_fault_status(r.text)) {
        parsed = true;
        ax.faults = *f;
      }
      break;
    default: break;
  }
  if (!parsed) {
    ++ax.stats.garbage;
    on_failure(ax, "unreadable answer '" + r.text + "' to " + req.wire, now);
    return;
  }
  on_success(ax, now);
}

void FaulhaberDriver::read_input(MonoTime now) {
  std::array<std::uint8_t, 512> buf{};
  for (int i = 0; i < 64; ++i) {
    auto n = transport_->read(buf);
    if (!n) {
      transport_error_ = n.error().message();
      return;
    }
    if (*n == 0) break;
    items_.clear();
    parser_.feed(std::span<const std::uint8_t>{buf.data(), *n}, items_);
    for (const auto& item : items_) on_reply(item, now);
  }
}

void FaulhaberDriver::flush() {
  while (!tx_.empty()) {
    auto n = transport_->write(tx_);
    if (!n) {
      transport_error_ = n.error().message();
      tx_.clear();
      return;
    }
    if (*n == 0) return;  // the line is full; the rest goes next poll
    tx_.erase(tx_.begin(), tx_.begin() + static_cast<std::ptrdiff_t>(*n));
  }
}

void FaulhaberDriver::send_next(MonoTime now) {
  if (!in_flight_.empty() || queue_.empty() || !tx_.empty() || now < quiet_until_) return;
  // Anything still waiting now answers a request we already gave up on: drop it.
  std::array<std::uint8_t, 256> stale{};
  for (int i = 0; i < 16; ++i) {
    auto n = transport_->read(stale);
    if (!n || *n == 0) break;
  }
  parser_.reset();
  // One controller at a time (answers carry no node number and two drives answering at once would
  // collide), but its requests back to back: it answers them in order. Queries always answer; a
  // command answers only in ANSW2, which a power-cycled controller has forgotten. So a batch ends
  // with its first command: a missing OK then times the batch out instead of shifting a later
  // answer (a GST string is a valid POS number) onto the wrong request.
  const Axis axis = queue_.front().axis;
  while (!queue_.empty() && queue_.front().axis == axis && in_flight_.size() < kMaxBatch) {
    const Request r = queue_.front();
    faulhaber::encode(ctl(axis).cfg.node, r.cmd, r.arg, tx_);
    in_flight_.push_back(r);
    queue_.pop_front();
    if (!faulhaber::is_query(r.cmd)) break;
  }
  sent_at_ = now;
  flush();
}

void FaulhaberDriver::poll(MonoTime now) {
  if (transport_error_) return;
  read_input(now);
  if (!in_flight_.empty() && now - sent_at_ > ms(cfg_.reply_timeout_ms)) {
    AxisCtl& ax = ctl(in_flight_.front().axis);
    ++ax.stats.timeouts;
    const std::string what = in_flight_.front().wire;
    in_flight_.clear();
    on_failure(ax, "no answer to " + what + " within " + std::to_string(cfg_.reply_timeout_ms) + " ms", now);
    // A late answer must not be taken for the next request's: let the line go quiet first.
    quiet_until_ = now + ms(std::max(1, cfg_.reply_timeout_ms / 4));
  }
  flush();
  // A request answered within this poll lets the next one go at once; a few per poll at most.
  for (int i = 0; i < 8 && in_flight_.empty() && !transport_error_; ++i) {
    if (queue_.empty()) {
      if (now < next_cycle_) break;
      next_cycle_ = std::max(next_cycle_ + ms(cfg_.cycle_ms), now);
      plan_cycle(now);
      if (queue_.empty()) break;
    }
    if (now < quiet_until_) break;
    send_next(now);
    read_input(now);
  }
  for (auto& ax : axes_) ax.stats.lost = ax.state == State::lost;
}

Attitude FaulhaberDriver::attitude() const {
  return detail::attitude_of(axes_[index(Axis::pan)].measured, axes_[index(Axis::tilt)].measured);
}

Health FaulhaberDriver::health() const {
  if (transport_error_) return Health{HealthState::lost, "serial line " + cfg_.device + ": " + *transport_error_};
  for (const auto& ax : axes_)
    if (ax.state == State::lost) return Health{HealthState::lost, name(ax) + " not answering: " + ax.last_failure};
  for (const auto& ax : axes_) {
    if (ax.faults && ax.faults->any()) return Health{HealthState::degraded, name(ax) + " fault: " + faulhaber::describe(*ax.faults)};
    if (ax.state == State::init)
      return Health{HealthState::degraded, name(ax) + " not enabled yet" +
                                               (ax.last_error_answer.empty() ? std::string{} : " (" + ax.last_error_answer + ")")};
    if (ax.consecutive_failures > 0) return Health{HealthState::degraded, name(ax) + ": " + ax.last_failure};
    if (!ax.last_error_answer.empty()) return Health{HealthState::degraded, name(ax) + " refused " + ax.last_error_answer};
  }
  return Health{};
}

FaulhaberDriver::AxisStats FaulhaberDriver::stats(Axis a) const { return axes_[index(a)].stats; }

}  // namespace skytrack::gimbal
