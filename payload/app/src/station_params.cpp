// The parameter protocol: the list, one by name or index, and a set — echoed as PARAM_VALUE on the link
// it came from and on the downlink (every ground station hears the new value). A refused set (unknown
// name, out of range) is said at once as STATUSTEXT "param refused: NAME: REASON", which the ground
// station reads as the answer: MAVLink's parameter protocol has no refusal message in common.xml.
#include <skytrack/payload/station.hpp>

#include <skytrack/protocol/wire.hpp>

namespace skytrack::payload {
namespace {

namespace msg = protocol::msg;

msg::ParamValue param_value(const ParamValue& p) {
  msg::ParamValue v;
  protocol::wire::set_text(v.param_id, p.name);
  v.param_value = p.value;
  v.param_type = static_cast<std::uint8_t>(p.type);
  v.param_count = p.count;
  v.param_index = p.index;
  return v;
}

}  // namespace

void PayloadStation::on_param_request_list(const msg::ParamRequestList& m, const ReplyTo& to) {
  if (!addressed_to_us(m.target_system, m.target_component, settings_.identity, Addressee::camera)) return;
  for (std::size_t i = 0; i < params_.count(); ++i) send(to.link, Component::camera, param_value(*params_.by_index(i)));
}

void PayloadStation::on_param_request_read(const msg::ParamRequestRead& m, const ReplyTo& to) {
  if (!addressed_to_us(m.target_system, m.target_component, settings_.identity, Addressee::camera)) return;
  const auto p = m.param_index >= 0 ? params_.by_index(static_cast<std::size_t>(m.param_index))
                                    : params_.by_name(protocol::wire::text(m.param_id));
  if (!p) return;  // the protocol has no "no such parameter" answer: the ground times out
  send(to.link, Component::camera, param_value(*p));
}

void PayloadStation::on_param_set(const msg::ParamSet& m, const ReplyTo& to) {
  if (!addressed_to_us(m.target_system, m.target_component, settings_.identity, Addressee::camera)) return;
  const std::string name{protocol::wire::text(m.param_id)};
  const auto r = params_.set(name, m.param_value);
  if (r.status != ParamSetStatus::ok) {
    log_->warn("PARAM_SET {} = {} refused: {}", name, m.param_value, to_string(r.status));
    status_text(make_event(EventKind::param_refused, name + ": " + std::string{to_string(r.status)}));
  }
  if (!r.current) return;
  const auto v = param_value(*r.current);
  send(to.link, Component::camera, v);
  if (to.link != LinkId::downlink) send(LinkId::downlink, Component::camera, v);
}

}  // namespace skytrack::payload
