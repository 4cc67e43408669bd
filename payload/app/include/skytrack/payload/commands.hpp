#pragma once
// COMMAND_LONG → what to do and which MAV_RESULT to answer (reference 2.2–2.4). Pure: the decision
// is made from the command's fields alone; the app carries out the action. Commands for another
// system, or for one of our components that is not the one addressed, get no answer at all (another
// component answers them). Retries (confirmation > 0) of a command already answered get the same
// answer again without being executed twice.
#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <skytrack/protocol/messages.hpp>
#include <skytrack/shared/clock.hpp>

namespace skytrack::payload {

struct CommandLong {
  std::uint16_t command = 0;
  std::array<float, 7> param{};
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint8_t confirmation = 0;
  std::uint8_t source_system = 0;
  std::uint8_t source_component = 0;
};

// Actions, in the payload's own units.
struct TrackPoint { double x = 0, y = 0, radius = 0; };                 // normalised 0..1
struct TrackRectangle { double x0 = 0, y0 = 0, x1 = 0, y1 = 0; };       // normalised, top-left/bottom-right
struct StopTracking {};
struct GimbalPitchYaw {                                                 // NaN = not given
  double pitch_rad, yaw_rad, pitch_rate_rads, yaw_rate_rads;
  std::uint32_t flags;
};
struct RequestMessage {
  std::uint32_t message_id = 0;
  float param2 = 0;                    // message-specific (VIDEO_STREAM_*: the stream id, 0 = all)
};
struct SetMessageInterval { std::uint32_t message_id = 0; double interval_us = 0; };
struct GimbalConfigure {};             // the app arbitrates (ControlArbiter, params 1-4)
using CommandAction = std::variant<TrackPoint, TrackRectangle, StopTracking, GimbalPitchYaw, RequestMessage,
                                   SetMessageInterval, GimbalConfigure>;

struct Identity {
  std::uint8_t system_id = 1;
  std::uint8_t camera_component = 100;
  std::uint8_t gimbal_component = 154;
};

struct CommandDecision {
  bool answer = true;                    // false: not for us, stay silent
  std::uint8_t from_component = 0;       // which of our components answers
  protocol::MavResult result = protocol::MavResult::UNSUPPORTED;
  std::optional<CommandAction> action;   // set when the command is to be executed
  bool duplicate = false;                // a retry: the result is the stored one, do not execute
  std::string reason;                    // for the log when not accepted
};

// Classifies a command. `is_streamable(msgid)` and `is_requestable(msgid)` say which message ids the
// app can stream / send on request; they decide SET_MESSAGE_INTERVAL / REQUEST_MESSAGE answers.
class CommandTable {
 public:
  struct Capabilities {
    std::vector<std::uint32_t> requestable;   // REQUEST_MESSAGE answers these
    std::vector<std::uint32_t> streamable;    // SET_MESSAGE_INTERVAL accepts these
    bool gimbal_manager = true;               // false (gimbal.role device): the manager commands are not ours
  };
  // Every MAV_CMD the payload acts on (as COMMAND_LONG and as COMMAND_INT); all others get UNSUPPORTED.
  [[nodiscard]] static std::span<const protocol::MavCmd> handled();
  CommandTable(Identity id, Capabilities caps);

  [[nodiscard]] CommandDecision decide(const CommandLong& cmd, MonoTime now);
  // The app reports the final result of an executed command (it may differ from `accepted` when the
  // action failed), so a retry gets that one.
  void record_result(const CommandLong& cmd, protocol::MavResult result, MonoTime now);

 private:
  struct Answered {
    CommandLong cmd;
    protocol::MavResult result;
    MonoTime at;
  };
  [[nodiscard]] CommandDecision classify(const CommandLong& cmd) const;
  [[nodiscard]] std::optional<Answered> find_answered(const CommandLong& cmd, MonoTime now) const;
  Identity id_;
  Capabilities caps_;
  std::vector<Answered> answered_;  // recent answers, for retries
};

}  // namespace skytrack::payload
