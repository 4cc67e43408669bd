#pragma once
// The ground station's protocol logic, with no sockets: typed messages in (on_message), typed
// messages out (the sink), time passed in (tick). GroundLink puts it on real links; tests can drive it
// directly. What it does on its own, every tick:
//   - HEARTBEAT (type GCS) at 1 Hz;
//   - discovery: REQUEST_MESSAGE(CAMERA_INFORMATION) to the camera every discovery_interval until the
//     payload answers, forever (a payload that starts late is still found); then, with video.source auto and
//     CAMERA_CAP_FLAGS_HAS_VIDEO_STREAM, REQUEST_MESSAGE(VIDEO_STREAM_INFORMATION) the same way (a bounded
//     number of times);
//   - TIMESYNC requests at 1 Hz (slower below 9600 bit/s), RTT from the echo; answers the payload's requests;
//   - COMMAND_LONG retries (CommandQueue), selection resends until SKYTRACK_SELECTION_RESULT;
//   - manual-control setpoints from the streamer (GIMBAL_MANAGER_SET_MANUAL_CONTROL).
// Each message goes out in its class of the uplink budget (uplink_budget.hpp): safety, selection,
// joystick or rest.
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "skytrack/gcs/client/command_queue.hpp"
#include "skytrack/gcs/client/config.hpp"
#include "skytrack/gcs/client/payload_view.hpp"
#include "skytrack/gcs/client/selection_fallback.hpp"
#include "skytrack/gcs/client/uplink_budget.hpp"
#include "skytrack/gcs/joystick/streamer.hpp"
#include "skytrack/protocol/messages.hpp"
#include "skytrack/shared/rate_limiter.hpp"
#include "skytrack/transfer/frame_transfer.hpp"
#include "skytrack/transfer/template_upload.hpp"

namespace skytrack::gcs {

// A sampled frame, reassembled.
struct ReceivedFrame {
  transfer::FrameHeader header;
  std::vector<std::uint8_t> jpeg;
  MonoTime received;
};

// One tracker status, kept for assertions over a time span.
struct TrackSample {
  MonoTime when;
  std::string state;
  double error_px;  // NaN when the target position is unknown
};

// A selection's outcome, known once final: the payload's answer, or, when it answered UNKNOWN_FRAME and
// the ground had the frame, the result of uploading the ground's own patch instead (selection_fallback.hpp).
struct SelectionOutcome {
  bool answered = false;
  std::uint8_t result = 0;       // SKYTRACK_SELECTION_STATUS
  bool fell_back = false;        // UNKNOWN_FRAME, and the ground's patch was uploaded in its place
  bool upload_complete = false;  // ... and the payload took it (tracking started there)
  std::string detail;            // why the fallback was not made, or how it failed
  [[nodiscard]] bool accepted() const { return answered && (result == 0 || (fell_back && upload_complete)); }
  [[nodiscard]] std::string describe() const;
};

struct ParamSetOutcome {
  bool confirmed = false;  // a PARAM_VALUE for the name came back
  float value = 0;         // what the payload now holds
  // The payload's reason when it refused the set ("unknown parameter", "value out of range", ...): it says
  // so in a STATUSTEXT "param refused: NAME: REASON" (MAVLink's parameter protocol has no refusal answer;
  // PARAM_ERROR is not in common.xml), sent at once, so a misnamed parameter fails without a timeout.
  std::string refused;
};

class GroundStation {
 public:
  using Sink = std::function<void(const protocol::Message&, link::Priority)>;
  GroundStation(const GcsConfig& config, const Clock& clock);

  void set_sink(Sink sink) { sink_ = std::move(sink); }
  void set_on_event(std::function<void(const std::string&)> f) { on_event_ = std::move(f); }
  void set_on_frame(std::function<void(const ReceivedFrame&)> f) { on_frame_ = std::move(f); }
  void set_on_tracker(std::function<void(const TrackerView&)> f) { on_tracker_ = std::move(f); }

  // A decoded message from the link; sysid/compid from its header.
  void on_message(const protocol::Message& m, std::uint8_t sysid, std::uint8_t compid);
  // Housekeeping (heartbeats, discovery, retries, setpoints). Call at >= 20 Hz.
  void tick();
  // Template chunks (the selection class), pulled by the link when its limiter has room.
  [[nodiscard]] std::optional<protocol::Message> next_bulk();
  [[nodiscard]] MonoTime next_bulk_wakeup() const;
  // Link-side counters the view shows.
  void note_link_counters(std::uint64_t rx_frames, std::uint64_t rx_lost, std::uint64_t rx_bad,
                          std::uint64_t tx_frames, std::uint64_t tx_dropped, bool signing);
  // Cumulative bytes the uplink sent per class (the limiter's counters): the LINK pane's shares.
  void note_uplink_sent(const ClassMeter::Counts& sent_bytes);
  // The receive-side signing counters (ReceiveCheck). New refusals become events (the first of each
  // reason, then at 10, 100, 1000, ...), and so does the first unsigned frame accepted with a key.
  void note_rx_signing(bool verified, bool require_signed, const protocol::VerifierStats& stats);

  // --- operator / mission actions ---
  CommandId command(std::uint16_t mav_cmd, std::array<float, 7> params, std::uint8_t target_component,
                    std::optional<double> timeout_s = std::nullopt);
  CommandId track_point(double x, double y, double radius, std::optional<double> timeout_s = std::nullopt);
  CommandId track_rectangle(double x1, double y1, double x2, double y2, std::optional<double> timeout_s = std::nullopt);
  CommandId stop_tracking(std::optional<double> timeout_s = std::nullopt);
  CommandId point_gimbal(double pitch_deg, double yaw_deg, std::optional<double> timeout_s = std::nullopt);
  CommandId centre_gimbal() { return point_gimbal(0.0, 0.0); }
  [[nodiscard]] std::optional<CommandOutcome> command_outcome(CommandId id) const { return commands_.outcome(id); }

  // A selection in the pixels of frame `frame_id` as shown (frame_w x frame_h: a sampled frame or a live
  // picture, either possibly scaled down); scaled to the camera's pixels (CAMERA_INFORMATION's resolution,
  // else the tracker status's frame size), which the payload cuts from. Resent until answered. When the
  // payload no longer has that frame and this station received it, the patch is uploaded instead.
  std::uint16_t select(std::uint32_t frame_id, PixelRect box, int frame_w, int frame_h);
  [[nodiscard]] std::optional<SelectionOutcome> selection_outcome(std::uint16_t request_id) const;

  // Starts a template upload (replacing one in progress). Errors name the problem. `placement`: where the
  // patch was cut (a payload frame and a box in camera pixels), so the payload searches there first.
  [[nodiscard]] expected<void, std::string> upload_template(transfer::TemplateImage image, std::uint8_t flags = 1,
                                                            std::optional<transfer::Placement> placement = {});

  // Joystick / keyboard rates, normalised; sent on change within the joystick's share (SetpointStreamer).
  void set_manual_rates(const ManualRates& rates) { rates_ = rates; }

  void request_parameters();
  void read_parameter(const std::string& name);
  void set_parameter(const std::string& name, float value);
  [[nodiscard]] std::optional<ParamSetOutcome> parameter_set_outcome(const std::string& name) const;

  [[nodiscard]] const PayloadView& view() const { return view_; }
  [[nodiscard]] const UplinkBudget& budget() const { return budget_; }
  [[nodiscard]] bool payload_seen() const;
  [[nodiscard]] const std::optional<ReceivedFrame>& latest_frame() const { return latest_frame_; }
  [[nodiscard]] const std::deque<TrackSample>& samples() const { return samples_; }
  [[nodiscard]] std::uint64_t setpoints_sent() const { return setpoints_sent_; }
  void event(const std::string& text);

 private:
  void send(const protocol::Message& m, UplinkClass c);
  void handle(const protocol::msg::Heartbeat& m, std::uint8_t sysid, std::uint8_t compid);
  void handle(const protocol::msg::SkytrackTrackerStatus& m);
  void handle(const protocol::msg::GimbalDeviceAttitudeStatus& m);
  void handle(const protocol::msg::Timesync& m);
  void handle(const protocol::msg::ParamValue& m);
  void handle(const protocol::msg::Statustext& m);
  void param_refused(std::string_view statustext);
  void handle(const protocol::msg::SkytrackLinkStats& m);
  void handle(const protocol::msg::CameraTrackingImageStatus& m);
  void handle(const protocol::msg::CameraInformation& m);
  void handle(const protocol::msg::VideoStreamInformation& m, std::uint8_t compid);
  void request_video_stream(MonoTime now);
  void uplink_heard();
  void on_selection_result(const protocol::msg::SkytrackSelectionResult& m);
  [[nodiscard]] expected<void, std::string> start_fallback(std::uint16_t request_id,
                                                           const protocol::msg::SkytrackTrackSelection& sent,
                                                           const SelectionSource& source);
  void fallback_progress();
  void resend_selections(MonoTime now);
  void resend_params(MonoTime now);
  void send_setpoint(MonoTime now);  // from the streamer, when one is due
  [[nodiscard]] MonoTime deadline(std::optional<double> timeout_s) const;

  GcsConfig config_;
  const Clock& clock_;
  Sink sink_;
  std::function<void(const std::string&)> on_event_;
  std::function<void(const ReceivedFrame&)> on_frame_;
  std::function<void(const TrackerView&)> on_tracker_;

  PayloadView view_;
  UplinkBudget budget_;  // before commands_ and streamer_, which it sizes
  CommandQueue commands_;
  std::map<CommandId, std::string> command_names_;
  ClassMeter class_meter_;
  SetpointStreamer streamer_;
  std::chrono::nanoseconds timesync_period_;
  std::chrono::nanoseconds discovery_period_;
  ManualRates rates_;
  std::uint64_t setpoints_sent_ = 0;

  struct PendingSelection {
    protocol::msg::SkytrackTrackSelection message;
    MonoTime last_sent;
    int attempts = 0;
    std::optional<SelectionSource> source;  // the frame it was drawn on, if this station received it
  };
  std::map<std::uint16_t, PendingSelection> selections_;
  std::map<std::uint16_t, SelectionOutcome> selection_results_;
  std::uint16_t next_request_id_ = 1;

  struct Fallback {
    std::uint16_t request_id = 0;
    std::uint16_t transfer_id = 0;
  };
  std::optional<Fallback> fallback_;  // the upload in progress stands for this selection
  std::deque<ReceivedFrame> recent_frames_;  // the last sampled frames, for select()'s fallback (bounded)
  std::size_t recent_frame_bytes_ = 0;
  std::optional<transfer::TemplateSender> upload_;
  std::uint16_t next_transfer_id_ = 1;  // random start (see the constructor)
  transfer::UploadState last_upload_state_ = transfer::UploadState::InProgress;

  transfer::FrameReassembler reassembler_;
  std::optional<ReceivedFrame> latest_frame_;
  std::deque<TrackSample> samples_;

  std::map<std::string, ParamSetOutcome> param_results_;
  struct PendingParam {
    float value = 0;
    MonoTime since;
    std::optional<MonoTime> last_sent;
  };
  std::map<std::string, PendingParam> param_resend_;

  MonoTime last_heartbeat_sent_{};
  MonoTime last_discovery_{};
  MonoTime last_video_request_{};
  int video_requests_ = 0;
  MonoTime last_timesync_{};
  std::optional<MonoTime> last_uplink_heard_;
  std::string last_statustext_;
  MonoTime last_statustext_at_{};
  bool downlink_was_up_ = false;
  bool uplink_was_up_ = false;
};

}  // namespace skytrack::gcs
