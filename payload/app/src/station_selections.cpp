// Operator selections (SKYTRACK_TRACK_SELECTION): handed to the frame loop, which finds the box in the
// frame the operator saw (frame ring) and answers; each request id is acted on once — a repeat gets the
// same answer again (or nothing while the loop still works on it).
#include <skytrack/payload/station.hpp>

namespace skytrack::payload {
namespace {

namespace msg = protocol::msg;
constexpr std::size_t kSelectionMemory = 32;

msg::SkytrackSelectionResult result(const ReplyTo& to, std::uint16_t request_id, std::uint32_t frame_id,
                                    protocol::SkytrackSelectionStatus outcome) {
  msg::SkytrackSelectionResult r;
  r.target_system = to.system;
  r.target_component = to.component;
  r.request_id = request_id;
  r.frame_id = frame_id;
  r.result = static_cast<std::uint8_t>(outcome);
  return r;
}

}  // namespace

void PayloadStation::on_selection(const msg::SkytrackTrackSelection& m, const ReplyTo& from) {
  if (!addressed_to_us(m.target_system, m.target_component, settings_.identity, Addressee::camera)) return;
  for (const auto& s : selections_) {
    if (s.system == from.system && s.request_id == m.request_id) {
      if (s.outcome) send(from.link, Component::camera, result(from, m.request_id, m.frame_id, *s.outcome));
      return;  // a repeat: the answer again, not the action
    }
  }
  log_->info("selection {} from {}/{}: frame {}, box {},{} {}x{} in {}x{}", m.request_id, from.system, from.component,
             m.frame_id, m.x, m.y, m.width, m.height, m.frame_width, m.frame_height);
  selections_.push_back({from.system, m.request_id, std::nullopt});
  if (selections_.size() > kSelectionMemory) selections_.pop_front();
  const cv::Rect2d box{static_cast<double>(m.x), static_cast<double>(m.y), static_cast<double>(m.width),
                       static_cast<double>(m.height)};
  frames_.push(SelectRequest{from, m.request_id, m.frame_id, box, m.frame_width, m.frame_height});
}

void PayloadStation::on_selection_done(const SelectionDone& e) {
  for (auto& s : selections_) {
    if (s.system == e.reply.system && s.request_id == e.request_id) s.outcome = e.outcome;
  }
  send(e.reply.link, Component::camera, result(e.reply, e.request_id, e.frame_id, e.outcome));
}

}  // namespace skytrack::payload
