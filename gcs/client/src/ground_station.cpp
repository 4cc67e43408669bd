#include "skytrack/gcs/client/ground_station.hpp"

#include "ground_station_detail.hpp"
#include "skytrack/protocol/command_long.hpp"
#include "skytrack/shared/overloaded.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <type_traits>
#include <utility>

namespace skytrack::gcs {

namespace msg = protocol::msg;
using namespace std::chrono_literals;

using detail::kLinkTimeout;
using detail::mono_ns;
using detail::short_name;

namespace {
constexpr std::size_t kMaxEvents = 200;
// Sampled frames kept for a selection's fallback: an operator may take a minute to draw (1 Hz, ~10 KB each).
constexpr std::size_t kRecentFrames = 64;
constexpr std::size_t kRecentFrameBytes = std::size_t{8} << 20;
constexpr auto kHeartbeatPeriod = 1s;
constexpr auto kTimesyncPeriod = 1s;
constexpr auto kParamGiveUp = 10s;
}  // namespace

double TrackerView::error_px() const {
  if (!std::isfinite(x_px) || !std::isfinite(y_px) || frame_w <= 0 || frame_h <= 0) return std::nan("");
  return std::hypot(x_px - frame_w / 2.0, y_px - frame_h / 2.0);
}

GroundStation::GroundStation(const GcsConfig& config, const Clock& clock)
    : config_{config},
      clock_{clock},
      budget_{config.links, config.uplink_budget, !config.signing.key_file.empty() && config.signing.sign_uplink},
      commands_{budget_.ack_timeout(std::chrono::milliseconds{config.commands.ack_timeout_ms})},
      streamer_{StreamPolicy{budget_.setpoint_interval(config.joystick.stream_rate_hz),
                             std::chrono::milliseconds{config.joystick.keepalive_ms}, config.joystick.min_change}},
      timesync_period_{budget_.rest_period(kTimesyncPeriod)},
      discovery_period_{budget_.rest_period(std::chrono::milliseconds{config.discovery_interval_ms})} {
  const auto start = clock_.now() - 1h;
  last_heartbeat_sent_ = last_discovery_ = last_timesync_ = last_video_request_ = start;
  // Transfer ids must differ between ground-station processes: a second one counting from 1 had its
  // upload answered with the first one's COMPLETE and never applied (issue 11). A random start makes a
  // repeat unlikely; the payload also tells transfers with one id apart by their content.
  next_transfer_id_ = static_cast<std::uint16_t>(1 + std::random_device{}() % 0xFFFF);
}

void GroundStation::event(const std::string& text) {
  view_.events.push_back(text);
  while (view_.events.size() > kMaxEvents) view_.events.pop_front();
  if (on_event_) on_event_(text);
}

void GroundStation::send(const protocol::Message& m, UplinkClass c) {
  if (sink_) sink_(m, priority_of(c));
}

MonoTime GroundStation::deadline(std::optional<double> timeout_s) const {
  const double s = timeout_s.value_or(config_.commands.default_timeout_s);
  return clock_.now() + std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>{s});
}

bool GroundStation::payload_seen() const {
  return view_.last_heartbeat && clock_.now() - *view_.last_heartbeat < kLinkTimeout;
}

void GroundStation::uplink_heard() { last_uplink_heard_ = clock_.now(); }

void GroundStation::note_link_counters(std::uint64_t rx_frames, std::uint64_t rx_lost, std::uint64_t rx_bad,
                                       std::uint64_t tx_frames, std::uint64_t tx_dropped, bool signing) {
  view_.link.rx_frames = rx_frames;
  view_.link.rx_lost = rx_lost;
  view_.link.rx_bad = rx_bad;
  view_.link.tx_frames = tx_frames;
  view_.link.tx_dropped = tx_dropped;
  view_.link.signing = signing;
}

void GroundStation::note_uplink_sent(const ClassMeter::Counts& sent_bytes) {
  class_meter_.sample(sent_bytes, clock_.now());
  view_.link.uplink_budget_bps = budget_.bits_per_second();
  view_.link.uplink_class_bps = class_meter_.bits_per_second(budget_.bits_per_byte());
}

namespace {
// 1, 10, 100, ...: counts worth telling the operator about (a flood of forged frames is one line a decade).
bool worth_an_event(std::uint64_t before, std::uint64_t now) {
  for (std::uint64_t mark = 1; mark <= now && mark <= std::numeric_limits<std::uint64_t>::max() / 10; mark *= 10) {
    if (before < mark) return true;
  }
  return false;
}
}  // namespace

void GroundStation::note_rx_signing(bool verified, bool require_signed, const protocol::VerifierStats& stats) {
  auto& l = view_.link;
  const protocol::VerifierStats before = l.rx_signing;
  l.rx_verified = verified;
  l.rx_require_signed = require_signed;
  l.rx_signing = stats;
  const std::pair<protocol::Rejection, std::pair<std::uint64_t, std::uint64_t>> reasons[] = {
      {protocol::Rejection::unsigned_frame, {before.unsigned_frame, stats.unsigned_frame}},
      {protocol::Rejection::bad_signature, {before.bad_signature, stats.bad_signature}},
      {protocol::Rejection::replay, {before.replay, stats.replay}},
      {protocol::Rejection::too_old, {before.too_old, stats.too_old}},
      {protocol::Rejection::too_many_streams, {before.too_many_streams, stats.too_many_streams}},
  };
  for (const auto& [reason, counts] : reasons) {
    if (worth_an_event(counts.first, counts.second)) {
      event("refused " + std::to_string(counts.second) + " frame(s) from the payload side: " +
            std::string{protocol::to_string(reason)});
    }
  }
  if (verified && before.accepted_unsigned == 0 && stats.accepted_unsigned > 0) {
    event("downlink unsigned: accepting unsigned frames from the payload (signing.downlink_require_signed: false)");
  }
}

void GroundStation::tick() {
  const MonoTime now = clock_.now();
  const auto& id = config_.identity;
  if (now - last_heartbeat_sent_ >= kHeartbeatPeriod) {
    last_heartbeat_sent_ = now;
    msg::Heartbeat hb;
    hb.type = std::to_underlying(protocol::MavType::GCS);
    hb.autopilot = std::to_underlying(protocol::MavAutopilot::INVALID);
    hb.system_status = std::to_underlying(protocol::MavState::ACTIVE);
    send(hb, UplinkClass::rest);
  }
  if (!view_.camera_information && now - last_discovery_ >= discovery_period_) {
    last_discovery_ = now;
    msg::CommandLong c;
    c.target_system = id.payload_system;
    c.target_component = id.camera_component;
    c.command = std::to_underlying(protocol::MavCmd::REQUEST_MESSAGE);
    c.param1 = static_cast<float>(msg::CameraInformation::ID);
    send(c, UplinkClass::rest);
  }
  request_video_stream(now);
  if (now - last_timesync_ >= timesync_period_) {
    last_timesync_ = now;
    msg::Timesync ts;
    ts.tc1 = 0;
    ts.ts1 = mono_ns(now);
    send(ts, UplinkClass::rest);
  }
  for (const auto& c : commands_.due(now)) send(c, command_class(c.command));
  resend_selections(now);
  resend_params(now);
  send_setpoint(now);
  reassembler_.expire(now);
  view_.link.images_received = reassembler_.stats().completed;
  view_.link.images_dropped = reassembler_.stats().dropped_incomplete;

  const bool down = payload_seen();
  // Answers come at least every time sync period (slower below 9600 bit/s): silence is news once one
  // exchange may have been lost on the way (two periods and a round trip; 3 s at 9600 bit/s and above).
  const auto uplink_timeout = std::max<std::chrono::nanoseconds>(kLinkTimeout, 2 * timesync_period_ + 1s);
  const bool up = last_uplink_heard_ && now - *last_uplink_heard_ < uplink_timeout;
  view_.link.downlink_up = down;
  view_.link.uplink_up = up;
  if (down != downlink_was_up_) event(down ? "downlink up (payload heartbeats)" : "downlink down (no heartbeat for 3 s)");
  if (up != uplink_was_up_) {
    const auto s = std::chrono::duration_cast<std::chrono::seconds>(uplink_timeout).count();
    event(up ? "uplink up (payload answers)" : "uplink down (no answer for " + std::to_string(s) + " s)");
  }
  downlink_was_up_ = down;
  uplink_was_up_ = up;

  if (upload_) {
    const auto& p = upload_->progress();
    view_.upload.active = upload_->state() == transfer::UploadState::InProgress;
    view_.upload.state = std::string{transfer::to_string(upload_->state())};
    view_.upload.chunks_total = p.chunks_total;
    view_.upload.chunks_acked = p.chunks_acked;
    view_.upload.retransmissions = p.retransmissions;
    if (upload_->state() != last_upload_state_) {
      last_upload_state_ = upload_->state();
      std::string text = "template upload: " + view_.upload.state;
      if (upload_->state() == transfer::UploadState::Rejected) {
        view_.upload.detail =
            short_name(protocol::to_string(upload_->remote_status()), "SKYTRACK_TRANSFER_STATUS_");
        text += " (" + view_.upload.detail + ")";
      }
      event(text);
    }
  }
  fallback_progress();
}

void GroundStation::resend_params(MonoTime now) {
  const auto& id = config_.identity;
  for (auto it = param_resend_.begin(); it != param_resend_.end();) {
    auto& pending = it->second;
    if (now - pending.since >= kParamGiveUp) {
      event("PARAM_SET " + it->first + ": no PARAM_VALUE, given up");
      it = param_resend_.erase(it);
      continue;
    }
    if (pending.last_sent && now - *pending.last_sent < std::chrono::milliseconds{config_.commands.ack_timeout_ms}) {
      ++it;
      continue;
    }
    pending.last_sent = now;
    msg::ParamSet ps;
    ps.target_system = id.payload_system;
    ps.target_component = id.camera_component;
    protocol::wire::set_text(ps.param_id, it->first);
    ps.param_value = pending.value;
    ps.param_type = view_.params.contains(it->first) ? view_.params[it->first].type
                                                    : std::to_underlying(protocol::MavParamType::REAL32);
    send(ps, UplinkClass::rest);
    ++it;
  }
}

void GroundStation::send_setpoint(MonoTime now) {
  const auto& id = config_.identity;
  if (auto sp = streamer_.update(rates_, now)) {
    msg::GimbalManagerSetManualControl m;
    m.target_system = id.payload_system;
    m.target_component = 0;  // every component of the payload system; the gimbal manager acts on it
    m.gimbal_device_id = id.gimbal_component;
    m.pitch = std::nanf("");
    m.yaw = std::nanf("");
    m.pitch_rate = static_cast<float>(sp->pitch);
    m.yaw_rate = static_cast<float>(sp->yaw);
    send(m, UplinkClass::joystick);
    ++setpoints_sent_;
  }
}

std::optional<protocol::Message> GroundStation::next_bulk() {
  if (!upload_ || upload_->state() != transfer::UploadState::InProgress) return std::nullopt;
  auto m = upload_->next(clock_.now());
  if (!m) return std::nullopt;
  return std::visit([](const auto& x) { return protocol::Message{x}; }, *m);
}

MonoTime GroundStation::next_bulk_wakeup() const {
  if (!upload_ || upload_->state() != transfer::UploadState::InProgress) return clock_.now() + 1h;
  return upload_->next_wakeup();
}

void GroundStation::on_message(const protocol::Message& message, std::uint8_t sysid, std::uint8_t compid) {
  if (sysid != config_.identity.payload_system) return;  // another vehicle or ground station
  const MonoTime now = clock_.now();
  std::visit(Overloaded{
                 [&](const msg::Heartbeat& m) { handle(m, sysid, compid); },
                 [&](const msg::SkytrackTrackerStatus& m) { handle(m); },
                 [&](const msg::GimbalDeviceAttitudeStatus& m) { handle(m); },
                 [&](const msg::Timesync& m) { handle(m); },
                 [&](const msg::ParamValue& m) { handle(m); },
                 [&](const msg::Statustext& m) { handle(m); },
                 [&](const msg::SkytrackLinkStats& m) { handle(m); },
                 [&](const msg::CameraTrackingImageStatus& m) { handle(m); },
                 [&](const msg::CameraInformation& m) {
                   if (compid == config_.identity.camera_component) handle(m);
                 },
                 [&](const msg::VideoStreamInformation& m) { handle(m, compid); },
                 [&](const msg::CommandAck& m) {
                   uplink_heard();
                   if (auto id = commands_.on_ack(m, compid, now)) {
                     auto name = short_name(protocol::to_string(static_cast<protocol::MavCmd>(m.command)), "MAV_CMD_");
                     event("ACK " + name + ": " +
                           short_name(protocol::to_string(static_cast<protocol::MavResult>(m.result)), "MAV_RESULT_"));
                   }
                 },
                 [&](const msg::SkytrackSelectionResult& m) { on_selection_result(m); },
                 [&](const msg::SkytrackTemplateAck& m) {
                   uplink_heard();
                   if (upload_) upload_->on_ack(m, now);
                 },
                 [&](const msg::SkytrackFrameChunk& m) {
                   if (auto done = reassembler_.on_chunk(m, now)) {
                     if (auto size = transfer::check_frame_jpeg(done->jpeg); !size) {
                       // Never decoded; logged on the first and every 100th, a flood must not fill the log.
                       if (view_.link.images_refused++ % 100 == 0) {
                         event("frame " + std::to_string(done->header.frame_id) + " refused (" +
                               std::to_string(view_.link.images_refused) + " so far): " + size.error());
                       }
                       return;
                     }
                     latest_frame_ = ReceivedFrame{done->header, std::move(done->jpeg), now};
                     recent_frames_.push_back(*latest_frame_);
                     recent_frame_bytes_ += latest_frame_->jpeg.size();
                     while (recent_frames_.size() > kRecentFrames || recent_frame_bytes_ > kRecentFrameBytes) {
                       recent_frame_bytes_ -= recent_frames_.front().jpeg.size();
                       recent_frames_.pop_front();
                     }
                     if (on_frame_) on_frame_(*latest_frame_);
                   }
                 },
                 [](const auto&) {},
             },
             message);
}

void GroundStation::handle(const msg::Heartbeat& m, std::uint8_t, std::uint8_t compid) {
  if (compid != config_.identity.camera_component && compid != config_.identity.gimbal_component) return;
  if (compid == config_.identity.camera_component || !view_.last_heartbeat) view_.last_heartbeat = clock_.now();
  (void)m;
}

void GroundStation::handle(const msg::Timesync& m) {
  const MonoTime now = clock_.now();
  if (m.tc1 == 0) {  // the payload asks: echo with our time
    msg::Timesync reply;
    reply.tc1 = mono_ns(now);
    reply.ts1 = m.ts1;
    reply.target_system = config_.identity.payload_system;
    send(reply, UplinkClass::rest);
    return;
  }
  const std::int64_t sent = m.ts1, at = mono_ns(now);
  if (sent > 0 && sent <= at && at - sent < 60'000'000'000LL) {
    view_.link.rtt_ms = static_cast<double>(at - sent) / 1e6;
    uplink_heard();
  }
}

CommandId GroundStation::command(std::uint16_t mav_cmd, std::array<float, 7> p, std::uint8_t target_component,
                                 std::optional<double> timeout_s) {
  const auto c = protocol::make_command_long(config_.identity.payload_system, target_component, mav_cmd, p);
  const CommandId id = commands_.submit(c, clock_.now(), deadline(timeout_s));
  for (const auto& due : commands_.due(clock_.now())) send(due, command_class(due.command));
  return id;
}

CommandId GroundStation::track_point(double x, double y, double radius, std::optional<double> timeout_s) {
  return command(static_cast<std::uint16_t>(protocol::MavCmd::CAMERA_TRACK_POINT),
                 {static_cast<float>(x), static_cast<float>(y), static_cast<float>(radius), 0, 0, 0, 0},
                 config_.identity.camera_component, timeout_s);
}

CommandId GroundStation::track_rectangle(double x1, double y1, double x2, double y2, std::optional<double> timeout_s) {
  return command(static_cast<std::uint16_t>(protocol::MavCmd::CAMERA_TRACK_RECTANGLE),
                 {static_cast<float>(x1), static_cast<float>(y1), static_cast<float>(x2), static_cast<float>(y2), 0, 0, 0},
                 config_.identity.camera_component, timeout_s);
}

CommandId GroundStation::stop_tracking(std::optional<double> timeout_s) {
  return command(static_cast<std::uint16_t>(protocol::MavCmd::CAMERA_STOP_TRACKING), {}, config_.identity.camera_component,
                 timeout_s);
}

CommandId GroundStation::point_gimbal(double pitch_deg, double yaw_deg, std::optional<double> timeout_s) {
  const float nan = std::nanf("");
  return command(static_cast<std::uint16_t>(protocol::MavCmd::DO_GIMBAL_MANAGER_PITCHYAW),
                 {static_cast<float>(pitch_deg), static_cast<float>(yaw_deg), nan, nan, 0, 0,
                  static_cast<float>(config_.identity.gimbal_component)},
                 config_.identity.gimbal_component, timeout_s);  // gimbal commands go to (and are acked by) the gimbal
}

expected<void, std::string> GroundStation::upload_template(transfer::TemplateImage image, std::uint8_t flags,
                                                           std::optional<transfer::Placement> placement) {
  transfer::SenderConfig sc;
  sc.target_system = config_.identity.payload_system;
  sc.target_component = config_.identity.camera_component;
  sc.flags = flags;
  sc.placement = placement;
  sc.chunk_size = budget_.chunk_size();  // one chunk holds the slow line only a fraction of a second
  const auto w = image.width, h = image.height;
  const std::uint16_t transfer_id = next_transfer_id_;
  next_transfer_id_ = static_cast<std::uint16_t>(transfer_id == 0xFFFF ? 1 : transfer_id + 1);  // 0 is no transfer
  auto sender = transfer::make_sender(std::move(image), transfer_id, sc, clock_.now());
  if (!sender) return unexpected(std::string{"template refused before sending: "} + std::string{transfer::to_string(sender.error())});
  if (fallback_) {  // a selection's fallback upload is replaced: that selection has failed
    selection_results_[fallback_->request_id] =
        SelectionOutcome{true, static_cast<std::uint8_t>(protocol::SkytrackSelectionStatus::UNKNOWN_FRAME), true, false,
                         "the fallback upload was replaced by another upload"};
    fallback_.reset();
  }
  upload_.emplace(std::move(*sender));
  last_upload_state_ = transfer::UploadState::InProgress;
  view_.upload = UploadView{true, std::string{transfer::to_string(transfer::UploadState::InProgress)}, upload_->progress().chunks_total, 0, 0, {}};
  event("template upload started: " + std::to_string(w) + "x" + std::to_string(h) + ", " +
        std::to_string(view_.upload.chunks_total) + " chunks");
  return {};
}

void GroundStation::request_parameters() {
  msg::ParamRequestList r;
  r.target_system = config_.identity.payload_system;
  r.target_component = config_.identity.camera_component;
  send(r, UplinkClass::rest);
}

void GroundStation::read_parameter(const std::string& name) {
  msg::ParamRequestRead r;
  r.target_system = config_.identity.payload_system;
  r.target_component = config_.identity.camera_component;
  protocol::wire::set_text(r.param_id, name);
  r.param_index = -1;
  send(r, UplinkClass::rest);
}

void GroundStation::set_parameter(const std::string& name, float value) {
  param_results_.erase(name);
  param_resend_[name] = PendingParam{value, clock_.now(), std::nullopt};  // sent (and resent) by tick()
}

std::optional<ParamSetOutcome> GroundStation::parameter_set_outcome(const std::string& name) const {
  if (auto it = param_results_.find(name); it != param_results_.end()) return it->second;
  return std::nullopt;
}

}  // namespace skytrack::gcs
