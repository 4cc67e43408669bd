#include <skytrack/payload/mode_logic.hpp>

namespace skytrack::payload {
using protocol::MavSeverity;

std::string_view to_string(TrackPhase p) {
  switch (p) {
    case TrackPhase::idle: return "IDLE";
    case TrackPhase::acquiring: return "ACQUIRING";
    case TrackPhase::tracking: return "TRACKING";
    case TrackPhase::coasting: return "COASTING";
    case TrackPhase::lost: return "LOST";
  }
  return "?";
}

std::string_view to_string(ControlSource s) {
  switch (s) {
    case ControlSource::hold: return "hold";
    case ControlSource::manual: return "manual";
    case ControlSource::tracker: return "tracker";
  }
  return "?";
}

std::string_view to_string(TemplateSource s) {
  switch (s) {
    case TemplateSource::stored: return "stored";
    case TemplateSource::selection: return "selection";
    case TemplateSource::upload: return "upload";
    case TemplateSource::track_command: return "track command";
  }
  return "?";
}

StatusEvent make_event(EventKind kind, std::string_view detail) {
  MavSeverity sev = MavSeverity::INFO;
  std::string text;
  switch (kind) {
    case EventKind::template_accepted: text = "template accepted"; break;
    case EventKind::template_rejected: text = "template rejected"; sev = MavSeverity::WARNING; break;
    case EventKind::target_locked: text = "target locked"; break;
    case EventKind::target_lost: text = "target lost"; sev = MavSeverity::WARNING; break;
    case EventKind::target_reacquired: text = "target re-acquired"; sev = MavSeverity::NOTICE; break;
    case EventKind::link_connected: text = "ground station connected"; break;
    case EventKind::link_lost: text = "link lost"; sev = MavSeverity::WARNING; break;
    case EventKind::link_back: text = "link back"; sev = MavSeverity::NOTICE; break;
    case EventKind::camera_failed: text = "camera failed"; sev = MavSeverity::ERROR; break;
    case EventKind::camera_back: text = "camera back"; sev = MavSeverity::NOTICE; break;
    case EventKind::gimbal_unhealthy: text = "gimbal unhealthy"; sev = MavSeverity::ERROR; break;
    case EventKind::gimbal_healthy: text = "gimbal healthy"; sev = MavSeverity::NOTICE; break;
    case EventKind::tracking_stopped: text = "tracking stopped"; break;
    case EventKind::param_refused: text = "param refused"; sev = MavSeverity::WARNING; break;
    case EventKind::loop_fault: text = "frame loop fault"; sev = MavSeverity::ERROR; break;
  }
  if (!detail.empty()) {
    text += ": ";
    text += detail;
  }
  if (text.size() > 50) text.resize(50);
  return StatusEvent{kind, sev, text};
}

void ModeLogic::engage(TemplateSource source) {
  engaged_ = true;
  ever_locked_ = false;
  source_ = source;
  phase_ = TrackPhase::acquiring;
}

void ModeLogic::disengage() {
  engaged_ = false;
  source_.reset();
  phase_ = TrackPhase::idle;
}

std::optional<StatusEvent> ModeLogic::on_phase(TrackPhase phase) {
  if (!engaged_) {
    phase_ = TrackPhase::idle;
    return std::nullopt;
  }
  const TrackPhase before = phase_;
  phase_ = phase;
  if (phase == before) return std::nullopt;
  if (phase == TrackPhase::tracking) {
    if (!ever_locked_) {
      ever_locked_ = true;
      return make_event(EventKind::target_locked);
    }
    if (before == TrackPhase::lost) return make_event(EventKind::target_reacquired);
    return std::nullopt;  // COASTING → TRACKING is the normal wobble, not worth a message
  }
  if (phase == TrackPhase::lost && ever_locked_) return make_event(EventKind::target_lost);
  return std::nullopt;
}

ControlSource ModeLogic::control_source(bool manual_active) const {
  if (manual_active) return ControlSource::manual;
  if (engaged_ && (phase_ == TrackPhase::tracking || phase_ == TrackPhase::coasting)) {
    return ControlSource::tracker;
  }
  return ControlSource::hold;
}

}  // namespace skytrack::payload
