// PayloadStation's gimbal protocol v2 handlers (gimbal_roles.hpp says what each role obeys): setpoints from
// ground stations and from an autopilot's gimbal manager, control arbitration, and the device's status to
// its manager.
#include <algorithm>
#include <cmath>

#include <skytrack/gimbal/params.hpp>
#include <skytrack/payload/station.hpp>

namespace skytrack::payload {
namespace {

namespace msg = protocol::msg;

std::optional<double> finite(float v) {
  if (!std::isfinite(v)) return std::nullopt;
  return static_cast<double>(v);
}

}  // namespace

bool PayloadStation::may_steer(const ReplyTo& from) {
  if (settings_.gimbal_role != GimbalRole::manager) return false;  // only our manager steers a device
  if (arbiter_.allows(Party{from.system, from.component})) return true;
  ++refused_setpoints_;
  return false;
}

void PayloadStation::point(const PointingRequest& r) {
  ManualSetpoint sp = r.setpoint;
  if (r.neutral || r.retract) {
    // Neutral: straight ahead; retract: stowed, as far down as the tilt axis goes (the nearest to a stow
    // position a pan/tilt gimbal without a retract mechanism has).
    sp.yaw_rad = 0.0;
    sp.pitch_rad = r.retract ? caps_.limit(gimbal::Axis::tilt).min_rad : 0.0;
    sp.pitch_rate_rads = sp.yaw_rate_rads = std::nan("");
  }
  if (r.yaw_refused && !yaw_refusal_told_) {
    yaw_refusal_told_ = true;  // once: the manager keeps streaming it
    status_text(make_event(EventKind::param_refused, "yaw in the earth frame: this gimbal has no heading, yaw ignored"));
  }
  frames_.push(ManualRequest{sp, clock_.now()});
}

void PayloadStation::on_manual(const msg::GimbalManagerSetManualControl& m, const ReplyTo& from) {
  const auto& id = settings_.identity;
  if (!addressed_to_us(m.target_system, m.target_component, id, Addressee::camera_or_gimbal)) return;
  if (!names_our_device(m.gimbal_device_id, id.gimbal_component) || !may_steer(from)) return;
  static const std::string rate_param = [] {
    for (const auto& spec : gimbal::control_param_table()) {
      if (spec.member == &gimbal::ControlParams::manual_rate_rads) return std::string{spec.name};
    }
    return std::string{};
  }();
  const double full_rate = params_.value(rate_param).value_or(1.0);
  const auto& tilt = caps_.limit(gimbal::Axis::tilt);
  const auto& pan = caps_.limit(gimbal::Axis::pan);
  // Unitless −1..1: angles as a share of the range on their side of zero, rates of the manual rate.
  const auto angle = [](double u, const gimbal::AxisLimits& lim) {
    const double v = std::clamp(u, -1.0, 1.0);
    return v >= 0 ? v * lim.max_rad : -v * lim.min_rad;
  };
  ManualSetpoint sp;
  if (auto p = finite(m.pitch)) sp.pitch_rad = angle(*p, tilt);
  if (auto y = finite(m.yaw)) sp.yaw_rad = angle(*y, pan);
  if (auto r = finite(m.pitch_rate)) sp.pitch_rate_rads = std::clamp(*r, -1.0, 1.0) * full_rate;
  if (auto r = finite(m.yaw_rate)) sp.yaw_rate_rads = std::clamp(*r, -1.0, 1.0) * full_rate;
  frames_.push(ManualRequest{sp, clock_.now()});
}

void PayloadStation::on_pitchyaw(const msg::GimbalManagerSetPitchyaw& m, const ReplyTo& from) {
  const auto& id = settings_.identity;
  if (!addressed_to_us(m.target_system, m.target_component, id, Addressee::camera_or_gimbal)) return;
  if (!names_our_device(m.gimbal_device_id, id.gimbal_component) || !may_steer(from)) return;
  ManualSetpoint sp;
  if (auto p = finite(m.pitch)) sp.pitch_rad = *p;
  if (auto y = finite(m.yaw)) sp.yaw_rad = *y;
  if (auto r = finite(m.pitch_rate)) sp.pitch_rate_rads = *r;
  if (auto r = finite(m.yaw_rate)) sp.yaw_rate_rads = *r;
  PointingRequest req;
  req.setpoint = sp;
  req.retract = (m.flags & static_cast<std::uint32_t>(protocol::GimbalManagerFlags::RETRACT)) != 0;
  req.neutral = (m.flags & static_cast<std::uint32_t>(protocol::GimbalManagerFlags::NEUTRAL)) != 0;
  point(req);
}

void PayloadStation::on_manager_set_attitude(const msg::GimbalManagerSetAttitude& m, const ReplyTo& from) {
  const auto& id = settings_.identity;
  if (!addressed_to_us(m.target_system, m.target_component, id, Addressee::camera_or_gimbal)) return;
  if (!names_our_device(m.gimbal_device_id, id.gimbal_component) || !may_steer(from)) return;
  point(pointing_from(m));
}

void PayloadStation::on_device_set_attitude(const msg::GimbalDeviceSetAttitude& m, const ReplyTo& from) {
  if (settings_.gimbal_role != GimbalRole::device) return;  // as our own manager, nobody sets the device directly
  if (!device_filter_.accepts(m, Party{from.system, from.component})) {
    ++refused_setpoints_;
    return;
  }
  device_manager_link_ = from.link;
  point(pointing_from(m));
}

protocol::MavResult PayloadStation::configure_control(const CommandLong& c, const ReplyTo& from) {
  const auto a = arbiter_.configure({c.param[0], c.param[1], c.param[2], c.param[3]}, Party{from.system, from.component});
  if (a.result != protocol::MavResult::ACCEPTED) {
    log_->info("DO_GIMBAL_MANAGER_CONFIGURE from {}/{}: {}", from.system, from.component, a.reason);
  } else {
    const auto p = arbiter_.primary();
    const auto s = arbiter_.secondary();
    log_->info("gimbal control: primary {}/{}, secondary {}/{}", p.system, p.component, s.system, s.component);
  }
  return a.result;
}

// Device role: the manager needs our attitude where it is (the autopilot sits on the pass-through), at the
// attitude rate, after answers and before bulk.
void PayloadStation::device_status_to_manager() {
  const auto snap = frames_.snapshot();
  auto m = make_attitude_status(snap, time_boot_ms(), device_id_in_device_messages(settings_.gimbal_role));
  m.target_system = settings_.gimbal_manager.system;
  m.target_component = settings_.gimbal_manager.component;
  send(device_manager_link_, Component::gimbal, m, link::Priority::setpoint);
}

// Device role, tracking: the frame loop's request goes to the autopilot's gimbal manager (ManagerClient says
// what to send); the manager answers with GIMBAL_DEVICE_SET_ATTITUDE, which on_device_set_attitude obeys.
void PayloadStation::ask_manager(const ManagerPointing& p) {
  if (settings_.gimbal_role != GimbalRole::device) return;
  const auto out = manager_client_.ask(p.setpoint, p.stop, clock_.now());
  if (out.take) send(device_manager_link_, Component::camera, *out.take, link::Priority::command);
  send(device_manager_link_, Component::camera, out.request, link::Priority::setpoint);
  if (out.release) send(device_manager_link_, Component::camera, *out.release, link::Priority::command);
}

void PayloadStation::on_command_ack(const msg::CommandAck& a, const ReplyTo& from) {
  if (settings_.gimbal_role != GimbalRole::device || Party{from.system, from.component} != settings_.gimbal_manager ||
      !addressed_to_us(a.target_system, a.target_component, settings_.identity, Addressee::camera)) {
    return;  // only our manager's answers to the camera (its client) count
  }
  if (manager_client_.on_ack(a)) {
    log_->info("gimbal manager {}/{}: {} our control", from.system, from.component,
               manager_client_.in_control() ? "accepted" : "refused");
  }
}

}  // namespace skytrack::payload
