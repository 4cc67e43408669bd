#pragma once
// The ncurses screen: set-up/tear-down (endwin always runs, also on errors) and drawing the panes.
//
//  ┌ title: session, keys ───────────────────────────────────────────────────────┐
//  │ frame (chafa cells, overlay drawn in)        │ LINK / TRACKER / GIMBAL /    │
//  │                                              │ PAYLOAD / UPLOAD / JOYSTICK  │
//  ├ events (newest last) ────────────────────────┴──────────────────────────────┤
//  └ prompt / help line ─────────────────────────────────────────────────────────┘
#include <string>
#include <vector>

#include "skytrack/gcs/client/payload_view.hpp"
#include "skytrack/gcs/console/controller.hpp"
#include "skytrack/gcs/console/frame_renderer.hpp"

namespace skytrack::gcs {

struct DrawInput {
  const PayloadView* view = nullptr;
  const ConsoleController* controller = nullptr;
  const CellGrid* frame = nullptr;
  std::optional<ShownFrame> shown;
  std::string joystick;   // "none" / "NAME pitch +0.30 yaw -0.10"
  std::string session;    // the session folder
  std::string message;    // last operator message (bad input, refused action)
  std::uint64_t setpoints_sent = 0;
};

// The status lines about what we receive from the payload: verified or not, counts, refusals by reason.
[[nodiscard]] std::vector<std::string> rx_signing_lines(const LinkView& link);

class Screen {
 public:
  Screen();   // initscr, colours, keypad, non-blocking input
  ~Screen();  // endwin
  Screen(const Screen&) = delete;
  Screen& operator=(const Screen&) = delete;

  [[nodiscard]] CellColours colours() const { return colours_; }
  [[nodiscard]] bool unicode() const { return unicode_; }
  // The size left for the frame pane now (changes with the terminal).
  [[nodiscard]] std::pair<int, int> frame_pane() const;
  void draw(const DrawInput& in);
  // Next key, or nullopt when none is waiting (never blocks).
  [[nodiscard]] std::optional<KeyPress> read_key();

 private:
  void draw_frame(const CellGrid& grid, int top, int left);
  void draw_status(const DrawInput& in, int top, int left, int width, int height);
  void draw_events(const DrawInput& in, int top, int height);
  [[nodiscard]] int pair(int fg, int bg) const;

  CellColours colours_ = CellColours::none;
  bool unicode_ = false;
  int palette_ = 0;  // 8 or 16 when colours are in use
};

}  // namespace skytrack::gcs
