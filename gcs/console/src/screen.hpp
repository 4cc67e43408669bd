#pragma once
// The ncurses screen: set-up/tear-down (endwin always runs, also on errors) and drawing the panes.
//
//  ┌ title: session, keys ───────────────────────────────────────────────────────┐
//  │ frame (chafa cells or a sixel image,          │ LINK / TRACKER / GIMBAL /    │
//  │        overlay drawn in)                      │                              │
//  │                                              │ PAYLOAD / UPLOAD / JOYSTICK  │
//  ├ events (newest last) ────────────────────────┴──────────────────────────────┤
//  └ prompt / help line ─────────────────────────────────────────────────────────┘
//
// Sixel mode: ncurses keeps the frame pane blank and the image is written straight to the terminal
// after ncurses' refresh — cursor saved (DECSC), moved to the pane's corner (CUP), the image, cursor
// restored (DECRC) — so ncurses' idea of the screen stays true. It is written only when it changed
// (a new generation) or the terminal was resized; when its size in cells changes, the old image's
// lines are repainted first so nothing of it stays.
#include <optional>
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
  const SixelImage* sixel = nullptr;  // sixel mode: the image (drawn instead of `frame`)
  std::uint64_t sixel_generation = 0; // changes whenever the image does
  std::optional<ShownFrame> shown;
  std::string video;      // LiveVideo::status(): "LIVE 320x240 15.0 fps" / "sampled frames: ..."
  std::string joystick;   // "none" / "NAME pitch +0.30 yaw -0.10"
  std::string session;    // the session folder
  std::string message;    // last operator message (bad input, refused action)
  std::uint64_t setpoints_sent = 0;
};

// The status lines about what we receive from the payload: verified or not, counts, refusals by reason.
[[nodiscard]] std::vector<std::string> rx_signing_lines(const LinkView& link);

class Screen {
 public:
  explicit Screen(bool sixel = false);  // initscr, colours, keypad, non-blocking input
  ~Screen();                            // endwin
  Screen(const Screen&) = delete;
  Screen& operator=(const Screen&) = delete;

  [[nodiscard]] CellColours colours() const { return colours_; }
  [[nodiscard]] bool unicode() const { return unicode_; }
  [[nodiscard]] bool sixel() const { return sixel_; }
  // The pixel size of a cell now (TIOCGWINSZ; the CellPixels default where the terminal does not say).
  [[nodiscard]] CellPixels cell_pixels() const;
  // The size left for the frame pane now (changes with the terminal).
  [[nodiscard]] std::pair<int, int> frame_pane() const;
  void draw(const DrawInput& in);
  // Next key, or nullopt when none is waiting (never blocks).
  [[nodiscard]] std::optional<KeyPress> read_key();

 private:
  void draw_frame(const CellGrid& grid, int top, int left);
  void write_sixel(const SixelImage& image, int top, int left);
  void draw_status(const DrawInput& in, int top, int left, int width, int height);
  void draw_events(const DrawInput& in, int top, int height);
  [[nodiscard]] int pair(int fg, int bg) const;

  CellColours colours_ = CellColours::none;
  bool unicode_ = false;
  int palette_ = 0;  // 8 or 16 when colours are in use
  bool sixel_ = false;
  // The sixel image on the terminal: its generation, its size in cells, the screen size it was written at.
  std::optional<std::uint64_t> sixel_shown_;
  int sixel_cols_ = 0, sixel_rows_ = 0, sixel_at_cols_ = 0, sixel_at_lines_ = 0;
};

}  // namespace skytrack::gcs
