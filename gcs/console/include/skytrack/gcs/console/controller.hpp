#pragma once
// The console's keyboard handling, as pure logic: keys in, actions out, time passed in. The ncurses
// front end maps its key codes to Key and carries the actions out; tests drive this directly.
//
// Modes:
//   NORMAL ──s──▶ SELECT (box over the shown frame: arrows move 4 px, H J K L move 16 px,
//     │  ▲                 + / - grow/shrink, w / W narrower/wider, e / E shorter/taller,
//     │  └── Esc / Enter ─  Enter confirms a selection naming the shown frame's id)
//     ├──u──▶ PROMPT "template file:"   Enter → upload that image; Esc cancels
//     └──p──▶ PROMPT "param NAME[=VALUE]:"  NAME reads it, NAME=VALUE sets it; Enter with nothing lists all
// NORMAL keys: arrows jog the gimbal (rate held for jog_hold after each press; key repeat keeps it),
//   c centre, t track the image centre (CAMERA_TRACK_POINT), x stop tracking, l list parameters, q quit.
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "skytrack/gcs/joystick/shaping.hpp"
#include "skytrack/gcs/session/overlay.hpp"
#include "skytrack/shared/clock.hpp"

namespace skytrack::gcs {

enum class Key {
  up, down, left, right, enter, escape, backspace,
  character,  // printable; see KeyPress::ch
};

struct KeyPress {
  Key key = Key::character;
  char ch = 0;
};

namespace action {
struct Quit {};
struct Centre {};
struct TrackCentre {};
struct StopTracking {};
struct Select {
  std::uint32_t frame_id;
  PixelRect box;
  int frame_w, frame_h;
  bool has_frame_id = true;  // false: a live picture without the payload's stamp (no frame to name)
};
struct Upload {
  std::string path;
};
struct ListParams {};
struct ReadParam {
  std::string name;
};
struct SetParam {
  std::string name;
  float value;
};
struct Message {  // something to tell the operator (bad input)
  std::string text;
};
}  // namespace action
using ConsoleAction = std::variant<action::Quit, action::Centre, action::TrackCentre, action::StopTracking,
                                   action::Select, action::Upload, action::ListParams, action::ReadParam,
                                   action::SetParam, action::Message>;

enum class ConsoleMode { normal, select, prompt_upload, prompt_param };

// The frame currently shown (what a selection refers to): a sampled frame, or a live picture whose SEI stamp
// names the payload's frame (has_frame_id false when a stream carries no stamp).
struct ShownFrame {
  std::uint32_t frame_id = 0;
  int width = 0, height = 0;
  bool live = false;
  bool has_frame_id = true;
};

class ConsoleController {
 public:
  ConsoleController(int select_box_px, double jog_rate, std::chrono::milliseconds jog_hold)
      : box_px_{select_box_px}, jog_rate_{jog_rate}, jog_hold_{jog_hold} {}

  [[nodiscard]] std::vector<ConsoleAction> on_key(KeyPress k, const std::optional<ShownFrame>& shown, MonoTime now);
  // The keyboard's contribution to the gimbal rates now (zero once jog_hold passed since the last arrow).
  [[nodiscard]] ManualRates jog_rates(MonoTime now) const;

  [[nodiscard]] ConsoleMode mode() const { return mode_; }
  [[nodiscard]] const std::optional<PixelRect>& selection_box() const { return box_; }
  [[nodiscard]] const std::string& prompt_text() const { return input_; }
  [[nodiscard]] std::string prompt_label() const;

 private:
  void clamp_box();
  std::vector<ConsoleAction> on_prompt_key(KeyPress k);
  std::vector<ConsoleAction> on_select_key(KeyPress k);
  std::vector<ConsoleAction> on_normal_key(KeyPress k, const std::optional<ShownFrame>& shown, MonoTime now);
  // 's': a box of box_px_ in the middle of the shown frame, or a message when none has arrived.
  std::optional<ConsoleAction> start_selection(const std::optional<ShownFrame>& shown, MonoTime now);

  int box_px_;
  double jog_rate_;
  std::chrono::milliseconds jog_hold_;
  ConsoleMode mode_ = ConsoleMode::normal;
  std::optional<PixelRect> box_;
  ShownFrame box_frame_;  // the frame the box was placed on (its id goes up on confirm)
  ManualRates jog_;
  MonoTime jog_until_{};
  std::string input_;
};

}  // namespace skytrack::gcs
