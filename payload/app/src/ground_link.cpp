#include <skytrack/payload/ground_link.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <skytrack/gimbal/params.hpp>
#include <skytrack/payload/command_int.hpp>
#include <skytrack/protocol/wire.hpp>
#include <skytrack/transfer/frame_transfer.hpp>

namespace skytrack::payload {
namespace {

namespace msg = protocol::msg;
using namespace std::chrono_literals;

constexpr std::uint32_t kLinkStatsId = msg::SkytrackLinkStats::ID;
constexpr std::uint32_t kFrameChunkId = msg::SkytrackFrameChunk::ID;
constexpr std::size_t kSelectionMemory = 32;

std::vector<StreamDefault> stream_defaults(const GroundLinkSettings& s) {
  const auto& t = s.telemetry;
  std::vector<StreamDefault> d{{msg::Heartbeat::ID, t.heartbeat_hz},
                               {msg::GimbalDeviceAttitudeStatus::ID, t.attitude_hz},
                               {msg::CameraTrackingImageStatus::ID, t.tracking_status_hz},
                               {msg::SkytrackTrackerStatus::ID, t.tracker_status_hz},
                               {kFrameChunkId, t.frames_hz},
                               {kLinkStatsId, 1.0}};
  if (s.gimbal_role == GimbalRole::manager) d.push_back({msg::GimbalManagerStatus::ID, t.manager_status_hz});
  return d;
}

CommandTable::Capabilities capabilities(const GroundLinkSettings& s) {
  CommandTable::Capabilities c;
  c.requestable = {msg::CameraInformation::ID, msg::GimbalDeviceInformation::ID};
  if (s.gimbal_role == GimbalRole::manager) c.requestable.push_back(msg::GimbalManagerInformation::ID);
  if (s.video.enabled) {
    c.requestable.push_back(msg::VideoStreamInformation::ID);
    c.requestable.push_back(msg::VideoStreamStatus::ID);
  }
  c.gimbal_manager = s.gimbal_role == GimbalRole::manager;
  for (const auto& d : stream_defaults(s)) c.streamable.push_back(d.message_id);
  return c;
}

}  // namespace

GroundLink::GroundLink(GroundLinkSettings settings, link::EventLoop& loop, link::Transport& uplink,
                       link::Transport& downlink, FrameLoop& frames, ParamTable& params,
                       const gimbal::Capabilities& caps, std::optional<protocol::SigningKey> key,
                       protocol::Signer* uplink_signer, protocol::Signer* downlink_signer,
                       std::shared_ptr<spdlog::logger> log)
    : settings_{std::move(settings)},
      loop_{loop},
      transports_{&uplink, &downlink},
      frames_{frames},
      params_{params},
      caps_{caps},
      log_{std::move(log)},
      boot_{loop.now()},
      have_key_{key.has_value()},
      uplink_signer_{uplink_signer},
      downlink_signer_{downlink_signer},
      scheduler_{stream_defaults(settings_)},
      commands_{settings_.identity, capabilities(settings_)},
      watchdog_{std::chrono::milliseconds{settings_.watchdogs.gcs_timeout_ms}},
      templates_{transfer::ReceiverConfig{.own_system = settings_.identity.system_id,
                                          .own_component = settings_.identity.camera_component}},
      device_filter_{settings_.gimbal_manager, settings_.identity.system_id, settings_.identity.gimbal_component} {
  const auto policy =
      settings_.signing_required ? protocol::SigningPolicy::require_signed : protocol::SigningPolicy::accept_unsigned;
  if (key) {
    for (auto& v : verifiers_) v = std::make_unique<protocol::Verifier>(*key, policy, loop_.clock());
    verifiers_[index(LinkId::uplink)]->adopt_into(uplink_signer_);
    verifiers_[index(LinkId::downlink)]->adopt_into(downlink_signer_);
  }
  downlink_encoders_[0] = std::make_unique<protocol::Encoder>(settings_.identity.system_id,
                                                              settings_.identity.camera_component, downlink_signer_);
  downlink_encoders_[1] = std::make_unique<protocol::Encoder>(settings_.identity.system_id,
                                                              settings_.identity.gimbal_component, downlink_signer_);
  link::RateLimiterConfig rl;
  rl.bits_per_second = settings_.uplink_bits_per_second;
  rl.bits_per_byte = 10;
  rl.command_queue_frames = 128;
  uplink_sender_ = std::make_unique<protocol::PacedSender>(loop_, uplink, rl, settings_.identity.system_id,
                                                           uplink_signer_);
  uplink_sender_->set_on_error([this](const link::LinkError&) { ++counters_[index(LinkId::uplink)].tx_errors; });
  uplink_sender_->set_on_sent([this](std::span<const std::uint8_t> frame, link::Priority) {
    counters_[index(LinkId::uplink)].tx_bytes += frame.size();
  });
}

GroundLink::~GroundLink() {
  if (!started_) return;
  for (auto* t : transports_) loop_.unwatch(t->fd());
  loop_.cancel(tick_timer_);
  loop_.cancel(uplink_timer_);
  if (device_timer_ != link::TimerId{}) loop_.cancel(device_timer_);
}

expected<void, link::LinkError> GroundLink::start() {
  for (LinkId l : {LinkId::uplink, LinkId::downlink}) {
    auto ok = loop_.watch(transports_[index(l)]->fd(), link::IoEvents::readable,
                          [this, l](link::IoEvents) { on_readable(l); });
    if (!ok) return unexpected(ok.error());
  }
  tick_timer_ = loop_.call_every(10ms, [this] { tick(); });
  const double hz = std::max(0.1, settings_.telemetry.heartbeat_hz);
  uplink_timer_ = loop_.call_every(std::chrono::nanoseconds{static_cast<std::int64_t>(1e9 / hz)},
                                   [this] { uplink_status(); });
  if (settings_.gimbal_role == GimbalRole::device && settings_.telemetry.attitude_hz > 0) {
    device_timer_ = loop_.call_every(
        std::chrono::nanoseconds{static_cast<std::int64_t>(1e9 / settings_.telemetry.attitude_hz)},
        [this] { device_status_to_manager(); });
  }
  started_ = true;
  return {};
}

std::uint32_t GroundLink::time_boot_ms() const {
  return static_cast<std::uint32_t>(std::chrono::duration_cast<std::chrono::milliseconds>(loop_.now() - boot_).count());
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
      handle(f, link);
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
    ++c.accepted;
    return true;
  }
  auto ok = verifiers_[index(link)]->check(frame);
  if (ok) {
    ++c.accepted;
    return true;
  }
  switch (ok.error()) {
    case protocol::Rejection::unsigned_frame: ++c.refused_unsigned; break;
    case protocol::Rejection::bad_signature: ++c.refused_bad_signature; break;
    case protocol::Rejection::replay: ++c.refused_replay; break;
    case protocol::Rejection::too_old:
    case protocol::Rejection::too_many_streams: ++c.refused_too_old; break;
  }
  return false;
}

void GroundLink::handle(const protocol::Frame& f, LinkId link) {
  const ReplyTo from{link, f.sysid, f.compid};
  const auto& id = settings_.identity;
  if (f.sysid == id.system_id && (f.compid == id.camera_component || f.compid == id.gimbal_component)) {
    return;  // our own traffic echoed back
  }
  switch (f.msgid) {
    case msg::Heartbeat::ID: {
      const auto h = *f.as<msg::Heartbeat>();
      if (h.type != static_cast<std::uint8_t>(protocol::MavType::GCS)) break;
      gcs_system_ = f.sysid;
      gcs_component_ = f.compid;
      const auto ev = watchdog_.heartbeat(loop_.now());
      if (ev == LinkEvent::connected) {
        status_text(make_event(EventKind::link_connected));
      } else if (ev == LinkEvent::back) {
        status_text(make_event(EventKind::link_back));
        frames_.push(LinkStateRequest{true});
      }
      break;
    }
    case msg::CommandLong::ID: on_command(to_command_long(*f.as<msg::CommandLong>(), f.sysid, f.compid), from); break;
    case msg::CommandInt::ID: on_command(to_command_long(*f.as<msg::CommandInt>(), f.sysid, f.compid), from); break;
    case msg::GimbalManagerSetManualControl::ID: on_manual(*f.as<msg::GimbalManagerSetManualControl>(), from); break;
    case msg::GimbalManagerSetPitchyaw::ID: on_pitchyaw(*f.as<msg::GimbalManagerSetPitchyaw>(), from); break;
    case msg::GimbalManagerSetAttitude::ID: on_manager_set_attitude(*f.as<msg::GimbalManagerSetAttitude>(), from); break;
    case msg::GimbalDeviceSetAttitude::ID: on_device_set_attitude(*f.as<msg::GimbalDeviceSetAttitude>(), from); break;
    case msg::ParamRequestList::ID: {
      const auto m = *f.as<msg::ParamRequestList>();
      if (m.target_system == id.system_id && (m.target_component == 0 || m.target_component == id.camera_component)) {
        on_param_request_list(from);
      }
      break;
    }
    case msg::ParamRequestRead::ID: on_param_request_read(*f.as<msg::ParamRequestRead>(), from); break;
    case msg::ParamSet::ID: on_param_set(*f.as<msg::ParamSet>(), from); break;
    case msg::SkytrackTrackSelection::ID: on_selection(*f.as<msg::SkytrackTrackSelection>(), from); break;
    case msg::SkytrackTemplateBegin::ID: on_template_begin(*f.as<msg::SkytrackTemplateBegin>(), from); break;
    case msg::SkytrackTemplateChunk::ID: on_template_chunk(*f.as<msg::SkytrackTemplateChunk>(), from); break;
    case msg::Timesync::ID: on_timesync(*f.as<msg::Timesync>(), from); break;
    default: break;
  }
}

void GroundLink::on_command(const CommandLong& c, const ReplyTo& from) {
  const MonoTime now = loop_.now();
  auto d = commands_.decide(c, now);
  if (!d.answer) return;
  if (d.duplicate || !d.action) {
    if (!d.reason.empty() && !d.duplicate) log_->info("command {} from {}/{}: {} ({})", c.command, from.system,
                                                      from.component, to_string(d.result), d.reason);
    ack(from, d.from_component, c.command, d.result);
    return;
  }
  std::visit(
      [&](auto& a) {
        using T = std::decay_t<decltype(a)>;
        if constexpr (std::is_same_v<T, TrackPoint> || std::is_same_v<T, TrackRectangle>) {
          const auto snap = frames_.snapshot();
          if (!snap.have_frame || !snap.camera_ok) {
            commands_.record_result(c, MavResult::temporarily_rejected, now);
            ack(from, d.from_component, c.command, MavResult::temporarily_rejected);
            return;
          }
          frames_.push(TrackCommandRequest{from, c, a});  // answered when the frame loop has tried
        } else if constexpr (std::is_same_v<T, StopTracking>) {
          frames_.push(StopRequest{from, c});
        } else if constexpr (std::is_same_v<T, GimbalPitchYaw>) {
          if (!may_steer(from)) {  // someone else is in control (DO_GIMBAL_MANAGER_CONFIGURE)
            commands_.record_result(c, MavResult::not_in_control, now);
            ack(from, d.from_component, c.command, MavResult::not_in_control);
            return;
          }
          PointingRequest r;
          r.setpoint = ManualSetpoint{a.pitch_rad, a.yaw_rad, a.pitch_rate_rads, a.yaw_rate_rads};
          r.retract = (a.flags & static_cast<std::uint32_t>(protocol::GimbalManagerFlags::RETRACT)) != 0;
          r.neutral = (a.flags & static_cast<std::uint32_t>(protocol::GimbalManagerFlags::NEUTRAL)) != 0;
          point(r);
          ack(from, d.from_component, c.command, MavResult::accepted);
        } else if constexpr (std::is_same_v<T, RequestMessage>) {
          const bool video = a.message_id == msg::VideoStreamInformation::ID || a.message_id == msg::VideoStreamStatus::ID;
          if (video && !names_our_stream(a.param2)) {
            commands_.record_result(c, MavResult::denied, now);
            ack(from, d.from_component, c.command, MavResult::denied);  // no such stream
            return;
          }
          ack(from, d.from_component, c.command, MavResult::accepted);
          send_requested(a.message_id, from);
        } else if constexpr (std::is_same_v<T, SetMessageInterval>) {
          const auto r = scheduler_.set_interval(a.message_id, a.interval_us, now);
          MavResult result = r == IntervalResult::accepted      ? MavResult::accepted
                             : r == IntervalResult::unsupported ? MavResult::unsupported
                                                                : MavResult::denied;
          if (r == IntervalResult::accepted && a.message_id == kFrameChunkId) {
            frames_.set_frame_interval_us(*scheduler_.interval_us(kFrameChunkId));
          }
          commands_.record_result(c, result, now);
          ack(from, d.from_component, c.command, result);
        } else if constexpr (std::is_same_v<T, GimbalConfigure>) {
          const MavResult r = configure_control(c, from);
          commands_.record_result(c, r, now);
          ack(from, d.from_component, c.command, r);
        }
      },
      *d.action);
}

void GroundLink::on_param_request_list(const ReplyTo& to) {
  for (std::size_t i = 0; i < params_.count(); ++i) {
    const auto p = *params_.by_index(i);
    msg::ParamValue v;
    protocol::wire::set_text(v.param_id, p.name);
    v.param_value = p.value;
    v.param_type = static_cast<std::uint8_t>(p.type);
    v.param_count = p.count;
    v.param_index = p.index;
    send(to.link, Component::camera, v);
  }
}

void GroundLink::on_param_request_read(const msg::ParamRequestRead& m, const ReplyTo& to) {
  const auto& id = settings_.identity;
  if (m.target_system != id.system_id || (m.target_component != 0 && m.target_component != id.camera_component)) {
    return;
  }
  const auto p = m.param_index >= 0 ? params_.by_index(static_cast<std::size_t>(m.param_index))
                                    : params_.by_name(protocol::wire::text(m.param_id));
  if (!p) return;  // the protocol has no "no such parameter" answer: the ground times out
  msg::ParamValue v;
  protocol::wire::set_text(v.param_id, p->name);
  v.param_value = p->value;
  v.param_type = static_cast<std::uint8_t>(p->type);
  v.param_count = p->count;
  v.param_index = p->index;
  send(to.link, Component::camera, v);
}

void GroundLink::on_param_set(const msg::ParamSet& m, const ReplyTo& to) {
  const auto& id = settings_.identity;
  if (m.target_system != id.system_id || (m.target_component != 0 && m.target_component != id.camera_component)) {
    return;
  }
  const std::string name{protocol::wire::text(m.param_id)};
  const auto r = params_.set(name, m.param_value);
  if (r.status != ParamSetStatus::ok) {
    log_->warn("PARAM_SET {} = {} refused: {}", name, m.param_value, to_string(r.status));
    status_text(make_event(EventKind::param_refused, name + ": " + std::string{to_string(r.status)}));
  }
  if (!r.current) return;
  msg::ParamValue v;
  protocol::wire::set_text(v.param_id, r.current->name);
  v.param_value = r.current->value;
  v.param_type = static_cast<std::uint8_t>(r.current->type);
  v.param_count = r.current->count;
  v.param_index = r.current->index;
  send(to.link, Component::camera, v);
  if (to.link != LinkId::downlink) send(LinkId::downlink, Component::camera, v);
}

void GroundLink::on_selection(const msg::SkytrackTrackSelection& m, const ReplyTo& from) {
  const auto& id = settings_.identity;
  if (m.target_system != id.system_id || (m.target_component != 0 && m.target_component != id.camera_component)) {
    return;
  }
  for (const auto& s : selections_) {
    if (s.system == from.system && s.request_id == m.request_id) {
      if (s.outcome) {  // a repeat: the answer again, not the action
        msg::SkytrackSelectionResult r;
        r.target_system = from.system;
        r.target_component = from.component;
        r.request_id = m.request_id;
        r.frame_id = m.frame_id;
        r.result = static_cast<std::uint8_t>(*s.outcome);
        send(from.link, Component::camera, r);
      }
      return;
    }
  }
  selections_.push_back({from.system, m.request_id, std::nullopt});
  if (selections_.size() > kSelectionMemory) selections_.pop_front();
  frames_.push(SelectRequest{from, m.request_id, m.frame_id, cv::Rect2d{static_cast<double>(m.x), static_cast<double>(m.y),
                                                                        static_cast<double>(m.width),
                                                                        static_cast<double>(m.height)},
                             m.frame_width, m.frame_height});
}

void GroundLink::on_template_begin(const msg::SkytrackTemplateBegin& m, const ReplyTo& from) {
  const auto& id = settings_.identity;
  if (m.target_system != id.system_id || (m.target_component != 0 && m.target_component != id.camera_component)) {
    return;
  }
  template_from_ = from;
  if (auto a = templates_.on_begin(m, from.system, from.component, loop_.now())) {
    send(from.link, Component::camera, *a);
  }
  finish_template(from);
}

void GroundLink::on_template_chunk(const msg::SkytrackTemplateChunk& m, const ReplyTo& from) {
  const auto& id = settings_.identity;
  if (m.target_system != id.system_id || (m.target_component != 0 && m.target_component != id.camera_component)) {
    return;
  }
  template_from_ = from;
  if (auto a = templates_.on_chunk(m, loop_.now())) send(from.link, Component::camera, *a);
  finish_template(from);
}

void GroundLink::finish_template(const ReplyTo& from) {
  auto img = templates_.take_completed();
  if (!img) return;
  using TS = protocol::SkytrackTransferStatus;
  const int type = img->format == transfer::PixelFormat::Bgr8 ? CV_8UC3 : CV_8UC1;
  cv::Mat patch = cv::Mat(img->height, img->width, type, img->bytes.data()).clone();
  const auto snap = frames_.snapshot();
  const cv::Size frame_size = snap.have_frame ? cv::Size{snap.width, snap.height} : cv::Size{640, 480};
  std::optional<SelectionError> bad;
  const auto& b = templates_.completed_begin();
  std::optional<TemplatePlacement> placement;  // a selection's patch, cut on the ground: search where it was
  if (b.box_width > 0 && b.box_height > 0) {
    placement = TemplatePlacement{b.frame_id, {b.box_x, b.box_y, b.box_width, b.box_height}};
    if (b.box_width > frame_size.width || b.box_height > frame_size.height) {
      bad = SelectionError::too_large;  // before the resize spends memory on it
    } else if (patch.size() != placement->box.size()) {
      // Cut from the ground's sampled-down copy: back to the camera's scale, which the tracker matches at.
      cv::resize(patch.clone(), patch, placement->box.size(), 0, 0, cv::INTER_LINEAR);
    }
  }
  if (!bad) bad = check_template(patch, frame_size, settings_.selection);
  std::uint8_t status = static_cast<std::uint8_t>(TS::COMPLETE);
  if (bad) {
    status = static_cast<std::uint8_t>(*bad == SelectionError::zero_variance ? TS::REJECTED_ZERO_VARIANCE
                                                                               : TS::REJECTED_SIZE);
    status_text(make_event(EventKind::template_rejected, to_string(*bad)));
  }
  const std::uint8_t flags = templates_.completed_flags();
  send(from.link, Component::camera, templates_.finish(status));
  if (bad) return;
  if ((flags & static_cast<std::uint8_t>(protocol::SkytrackTemplateFlags::STORE)) != 0 &&
      !settings_.template_store_path.empty()) {
    if (!cv::imwrite(settings_.template_store_path, patch)) {
      log_->warn("could not store the uploaded template in {}", settings_.template_store_path);
    }
  }
  const bool start = (flags & static_cast<std::uint8_t>(protocol::SkytrackTemplateFlags::START_TRACKING)) != 0;
  frames_.push(TemplateRequest{patch, TemplateSource::upload, start, placement});
}

void GroundLink::on_timesync(const msg::Timesync& m, const ReplyTo& from) {
  if (m.tc1 != 0) return;  // an answer to someone else
  msg::Timesync r;
  r.tc1 = std::chrono::duration_cast<std::chrono::nanoseconds>(loop_.now().time_since_epoch()).count();
  r.ts1 = m.ts1;
  r.target_system = from.system;
  r.target_component = from.component;
  send(from.link, Component::camera, r);
}

// ---------------------------------------------------------------- sending

template <class M>
void GroundLink::send(LinkId link, Component from, const M& message, link::Priority priority) {
  if (link == LinkId::uplink) {
    // Stamped (sequence number, signature) as it leaves the rate limiter; tx_bytes counted then.
    (void)uplink_sender_->send(component_id(from), message, priority);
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

void GroundLink::ack(const ReplyTo& to, std::uint8_t from_component, std::uint16_t command, MavResult result) {
  msg::CommandAck a;
  a.command = command;
  a.result = static_cast<std::uint8_t>(result);
  a.progress = result == MavResult::in_progress ? 0 : 255;
  a.target_system = to.system;
  a.target_component = to.component;
  send(to.link == LinkId::local ? LinkId::uplink : to.link,
       from_component == settings_.identity.gimbal_component ? Component::gimbal : Component::camera, a);
}

void GroundLink::status_text(const StatusEvent& e) {
  log_->info("event: {}", e.text);
  const auto m = make_statustext(e);
  send(LinkId::uplink, Component::camera, m);
  send(LinkId::downlink, Component::camera, m);
}

void GroundLink::send_requested(std::uint32_t message_id, const ReplyTo& to) {
  const auto snap = frames_.snapshot();
  const auto role = settings_.gimbal_role;
  const auto device_id = device_id_in_device_messages(role);
  const auto manager_device_id = device_id_in_manager_messages(role, settings_.identity.gimbal_component);
  switch (message_id) {
    case msg::CameraInformation::ID:
      send(to.link, Component::camera,
           make_camera_information(snap, time_boot_ms(), settings_.identity.gimbal_component, settings_.video.enabled));
      break;
    case msg::GimbalManagerInformation::ID:
      send(to.link, Component::gimbal, make_manager_information(caps_, time_boot_ms(), manager_device_id));
      break;
    case msg::GimbalDeviceInformation::ID:
      send(to.link, Component::gimbal, make_device_information(caps_, time_boot_ms(), device_id));
      break;
    case msg::VideoStreamInformation::ID:
      send(to.link, Component::camera, make_video_stream_information(settings_.video));
      break;
    case msg::VideoStreamStatus::ID:
      send(to.link, Component::camera, make_video_stream_status(settings_.video));
      break;
    case msg::Heartbeat::ID:
      send(to.link, Component::camera, make_heartbeat(Component::camera, snap.camera_ok));
      send(to.link, Component::gimbal, make_heartbeat(Component::gimbal, snap.health.usable()));
      break;
    case msg::GimbalDeviceAttitudeStatus::ID:
      send(to.link, Component::gimbal, make_attitude_status(snap, time_boot_ms(), device_id));
      break;
    case msg::GimbalManagerStatus::ID: {
      const auto p = arbiter_.primary();
      const auto s = arbiter_.secondary();
      send(to.link, Component::gimbal,
           make_manager_status(time_boot_ms(), manager_device_id, {p.system, p.component, s.system, s.component}));
      break;
    }
    case msg::CameraTrackingImageStatus::ID:
      send(to.link, Component::camera, make_tracking_image_status(snap));
      break;
    case msg::SkytrackTrackerStatus::ID:
      send(to.link, Component::camera, make_tracker_status(snap));
      break;
    default: break;  // frames and link stats only as streams
  }
}

void GroundLink::send_stream(std::uint32_t message_id) {
  if (message_id == kFrameChunkId) return;  // the frame loop samples frames itself
  if (message_id == kLinkStatsId) {
    link_stats();
    return;
  }
  send_requested(message_id, ReplyTo{LinkId::downlink, 0, 0});
}

void GroundLink::link_stats() {
  for (LinkId l : {LinkId::uplink, LinkId::downlink}) {
    const auto& c = counters_[index(l)];
    const auto& ps = parsers_[index(l)].stats();
    msg::SkytrackLinkStats m;
    m.time_boot_ms = time_boot_ms();
    m.link = static_cast<std::uint8_t>(l == LinkId::uplink ? protocol::SkytrackLinkId::UPLINK
                                                           : protocol::SkytrackLinkId::DOWNLINK);
    m.rx_bytes = static_cast<std::uint32_t>(c.rx_bytes);
    m.rx_good = static_cast<std::uint32_t>(c.accepted);
    m.rx_lost = static_cast<std::uint32_t>(ps.lost);
    m.rx_bad_crc = static_cast<std::uint32_t>(ps.bad_crc);
    m.rx_rejected = static_cast<std::uint32_t>(c.refused());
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
    send(LinkId::downlink, Component::camera, m);
  }
}

void GroundLink::uplink_status() {
  const auto snap = frames_.snapshot();
  send(LinkId::uplink, Component::camera, make_heartbeat(Component::camera, snap.camera_ok), link::Priority::setpoint);
  send(LinkId::uplink, Component::gimbal, make_heartbeat(Component::gimbal, snap.health.usable()),
       link::Priority::setpoint);
  if (settings_.uplink_status_hz > 0) {
    send(LinkId::uplink, Component::camera, make_tracking_image_status(snap), link::Priority::bulk);
  }
}

void GroundLink::tick() {
  const MonoTime now = loop_.now();
  for (const auto id : scheduler_.due(now)) send_stream(id);
  if (watchdog_.poll(now) == LinkEvent::lost) {
    status_text(make_event(EventKind::link_lost));
    frames_.push(LinkStateRequest{false});
    arbiter_.release(Party{gcs_system_, gcs_component_});  // a vanished station does not lock the others out
  }
  if (auto a = templates_.poll(now); a && template_from_) send(template_from_->link, Component::camera, *a);
}

void GroundLink::on_loop_event(LoopEvent event) {
  std::visit(
      [this](auto& e) {
        using T = std::decay_t<decltype(e)>;
        if constexpr (std::is_same_v<T, SelectionDone>) {
          for (auto& s : selections_) {
            if (s.system == e.reply.system && s.request_id == e.request_id) s.outcome = e.outcome;
          }
          msg::SkytrackSelectionResult r;
          r.target_system = e.reply.system;
          r.target_component = e.reply.component;
          r.request_id = e.request_id;
          r.frame_id = e.frame_id;
          r.result = static_cast<std::uint8_t>(e.outcome);
          send(e.reply.link, Component::camera, r);
        } else if constexpr (std::is_same_v<T, CommandDone>) {
          commands_.record_result(e.command, e.result, loop_.now());
          ack(e.reply, settings_.identity.camera_component, e.command.command, e.result);
        } else if constexpr (std::is_same_v<T, StatusDone>) {
          status_text(e.event);
        } else if constexpr (std::is_same_v<T, SampledFrame>) {
          const transfer::FrameHeader h{e.frame_id, e.capture_time_usec, static_cast<std::uint16_t>(e.width),
                                        static_cast<std::uint16_t>(e.height)};
          for (const auto& chunk : transfer::chunk_frame(h, e.jpeg)) send(LinkId::downlink, Component::camera, chunk);
        }
      },
      event);
}

std::string GroundLink::describe_counters() const {
  std::string out;
  for (LinkId l : {LinkId::uplink, LinkId::downlink}) {
    const auto& c = counters_[index(l)];
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "%s: rx %llu B, %llu frames, %llu accepted, refused %llu (unsigned %llu, bad signature %llu, "
                  "replay %llu, too old %llu, no key %llu), %llu datagrams from strangers, tx %llu B",
                  l == LinkId::uplink ? "uplink" : "downlink", static_cast<unsigned long long>(c.rx_bytes),
                  static_cast<unsigned long long>(c.rx_frames), static_cast<unsigned long long>(c.accepted),
                  static_cast<unsigned long long>(c.refused()), static_cast<unsigned long long>(c.refused_unsigned),
                  static_cast<unsigned long long>(c.refused_bad_signature),
                  static_cast<unsigned long long>(c.refused_replay), static_cast<unsigned long long>(c.refused_too_old),
                  static_cast<unsigned long long>(c.refused_no_key),
                  static_cast<unsigned long long>(c.rx_from_strangers), static_cast<unsigned long long>(c.tx_bytes));
    if (!out.empty()) out += "; ";
    out += buf;
  }
  return out;
}

// ground_link_gimbal.cpp sends this one too.
template void GroundLink::send<msg::GimbalDeviceAttitudeStatus>(LinkId, Component, const msg::GimbalDeviceAttitudeStatus&,
                                                                 link::Priority);

}  // namespace skytrack::payload
