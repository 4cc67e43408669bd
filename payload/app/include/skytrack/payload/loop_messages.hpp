#pragma once
// What crosses between the two threads of skytrack-payload (STYLE.md 7):
//   main (event loop: links, telemetry)  ──LoopRequest──▶  frame loop (camera → tracker → law → driver)
//   main                                  ◀──LoopEvent───   frame loop (posted onto the event loop)
// plus the LoopSnapshot the frame loop publishes after every frame for telemetry. Plain values only.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <opencv2/core.hpp>

#include <skytrack/gimbal/types.hpp>
#include <skytrack/payload/commands.hpp>
#include <skytrack/payload/frame_ring.hpp>
#include <skytrack/payload/mode_logic.hpp>
#include <skytrack/payload/watchdogs.hpp>
#include <skytrack/protocol/messages.hpp>
#include <skytrack/shared/clock.hpp>
#include <skytrack/tracking/tracker.hpp>

namespace skytrack::payload {

// Which link a request came in on, and who sent it, so the answer goes back the same way.
enum class LinkId : std::uint8_t { uplink = 0, downlink = 1, local = 2 };
struct ReplyTo {
  LinkId link = LinkId::local;
  std::uint8_t system = 0;
  std::uint8_t component = 0;
};

// --- main → frame loop ---
struct SelectRequest {  // SKYTRACK_TRACK_SELECTION
  ReplyTo reply;
  std::uint16_t request_id = 0;
  std::uint32_t frame_id = 0;
  cv::Rect2d box;                  // in that frame's pixels
  int frame_width = 0;             // as the operator saw it (0 = not given)
  int frame_height = 0;
};
struct TrackCommandRequest {      // CAMERA_TRACK_RECTANGLE / POINT on the newest frame
  ReplyTo reply;
  CommandLong command;
  std::variant<TrackPoint, TrackRectangle> what;
};
struct StopRequest {
  ReplyTo reply;
  std::optional<CommandLong> command;
};
// Where an uploaded patch was cut (SKYTRACK_TEMPLATE_BEGIN's frame_id and box): the ground station's
// own copy of a selection whose frame the payload no longer has.
struct TemplatePlacement {
  std::uint32_t frame_id = 0;     // the payload frame it came from
  cv::Rect box;                   // there, in camera pixels; the patch is scaled to its size
};
struct TemplateRequest {          // a stored or uploaded patch
  cv::Mat patch;
  TemplateSource source = TemplateSource::upload;
  bool start = true;              // start tracking with it now
  std::optional<TemplatePlacement> placement;  // none: search the whole frame
};
struct ManualRequest {
  ManualSetpoint setpoint;        // rad and rad/s, NaN = not given
  MonoTime received{};
};
struct LinkStateRequest { bool up = true; };
struct ControlParamRequest { std::string name; double value = 0.0; };
struct TrackerParamsRequest { tracking::Params params; };  // applies from the next template on
using LoopRequest = std::variant<SelectRequest, TrackCommandRequest, StopRequest, TemplateRequest, ManualRequest,
                                 LinkStateRequest, ControlParamRequest, TrackerParamsRequest>;

// --- frame loop → main ---
[[nodiscard]] protocol::SkytrackSelectionStatus to_outcome(SelectionError e);

struct SelectionDone {
  ReplyTo reply;
  std::uint16_t request_id = 0;
  std::uint32_t frame_id = 0;
  protocol::SkytrackSelectionStatus outcome = protocol::SkytrackSelectionStatus::REJECTED;
};
struct CommandDone {
  ReplyTo reply;
  CommandLong command;
  protocol::MavResult result = protocol::MavResult::FAILED;
};
struct StatusDone { StatusEvent event; };
struct SampledFrame {
  std::uint32_t frame_id = 0;
  std::uint64_t capture_time_usec = 0;
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> jpeg;
};
// gimbal.role device: where tracking wants the gimbal, for the autopilot's gimbal manager to carry out
// (GIMBAL_MANAGER_SET_PITCHYAW); rates, or angles with the law's angle output; NaN = not asked. `stop`: tracking
// ended, the rates are zero and the manager may give control back.
struct ManagerPointing {
  ManualSetpoint setpoint;
  bool stop = false;
};
using LoopEvent = std::variant<SelectionDone, CommandDone, StatusDone, SampledFrame, ManagerPointing>;

// Everything telemetry needs about the last processed frame.
struct LoopSnapshot {
  bool have_frame = false;
  std::uint64_t frame_id = 0;
  WallTime capture_wall{};
  MonoTime capture_time{};
  int width = 0;
  int height = 0;
  double hfov_rad = 0.0;
  TrackPhase phase = TrackPhase::idle;
  ControlSource control = ControlSource::hold;
  std::optional<TemplateSource> source;
  bool found = false;                 // detected in this frame
  cv::Point2d position{std::nan(""), std::nan("")};
  cv::Rect2d box;
  double score = std::nan("");
  double rotation_deg = 0.0;
  double scale = 1.0;
  cv::Rect window;
  double vx_pxs = 0.0;
  double vy_pxs = 0.0;
  double sigma_x_px = 0.0;
  double sigma_y_px = 0.0;
  double process_ms = 0.0;
  double fps = 0.0;                   // smoothed
  double latency_ms = 0.0;            // capture → gimbal command, this frame
  gimbal::Attitude attitude;
  gimbal::Health health;
  bool camera_ok = true;
  std::string camera_error;
  std::uint64_t faults = 0;           // exceptions out of a frame's processing (each stopped tracking)
};

}  // namespace skytrack::payload
