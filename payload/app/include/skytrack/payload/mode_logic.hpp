#pragma once
// Who drives the gimbal, and the events worth a STATUSTEXT. Pure logic, time passed in.
//
// Tracking is engaged by an autostart template, an operator selection, an uploaded template or a
// CAMERA_TRACK_* command, and disengaged by CAMERA_STOP_TRACKING. Control of the gimbal, each frame:
//   manual (fresh joystick rates, or an angle command)  >  tracker (TRACKING / COASTING)  >  hold
// so the joystick can nudge the view while tracking runs, and tracking goes on when the ground
// station is gone (its rates expire). Engaging a new target releases held manual angles.
//
// Tracker phases as the payload reports them (DESIGN.md "The tracker"):
//   IDLE ──engage──▶ ACQUIRING ──found──▶ TRACKING ──missed──▶ COASTING ──▶ LOST ──found──▶ TRACKING
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <skytrack/protocol/messages.hpp>
#include <skytrack/shared/clock.hpp>

namespace skytrack::payload {

enum class TrackPhase : std::uint8_t { idle, acquiring, tracking, coasting, lost };
[[nodiscard]] std::string_view to_string(TrackPhase p);

enum class ControlSource : std::uint8_t { hold, manual, tracker };
[[nodiscard]] std::string_view to_string(ControlSource s);

enum class TemplateSource : std::uint8_t { stored, selection, upload, track_command };
[[nodiscard]] std::string_view to_string(TemplateSource s);

enum class EventKind : std::uint8_t {
  template_accepted, template_rejected, target_locked, target_lost, target_reacquired,
  link_connected, link_lost, link_back, camera_failed, camera_back, gimbal_unhealthy, gimbal_healthy,
  tracking_stopped, param_refused, loop_fault,
};

struct StatusEvent {
  EventKind kind;
  protocol::MavSeverity severity;
  std::string text;   // ≤ 50 bytes: one STATUSTEXT without chunking
};
// The event's text, with an optional detail (a reason, a size), cut to 50 bytes.
[[nodiscard]] StatusEvent make_event(EventKind kind, std::string_view detail = {});

class ModeLogic {
 public:
  void engage(TemplateSource source);
  void disengage();
  [[nodiscard]] bool engaged() const { return engaged_; }
  [[nodiscard]] std::optional<TemplateSource> source() const { return source_; }

  // The tracker's phase after this frame; returns locked / lost / re-acquired on transitions.
  [[nodiscard]] std::optional<StatusEvent> on_phase(TrackPhase phase);
  [[nodiscard]] TrackPhase phase() const { return phase_; }

  [[nodiscard]] ControlSource control_source(bool manual_active) const;

 private:
  bool engaged_ = false;
  bool ever_locked_ = false;  // since the last engage
  std::optional<TemplateSource> source_;
  TrackPhase phase_ = TrackPhase::idle;
};

}  // namespace skytrack::payload
