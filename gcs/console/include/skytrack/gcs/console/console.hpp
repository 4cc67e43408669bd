#pragma once
// `skytrack-gcs console`: the interactive terminal ground station (ncurses). One loop thread: each turn
// runs the event loop for at most 10 ms (links, retries, uploads), reads keys and the joystick without
// waiting, takes the newest live-video picture (decoded on LiveVideo's own thread; never waited for), and
// redraws at most 10 times a second, so a dead link, a slow upload or a stalled stream never freezes it.
// The frame pane shows the live picture while the stream plays and the sampled frames otherwise.
#include "skytrack/gcs/client/station.hpp"

namespace skytrack::gcs {

struct ConsoleOptions {
  bool view = false;      // also open the OpenCV (Qt) window: drag a box with the mouse to select
  bool joystick = true;   // read an SDL2 joystick if config.joystick.enabled
  double redraw_hz = 10;  // screen refresh rate
};

// Runs until 'q', SIGINT or SIGTERM. Returns the process exit code.
int run_console(Station& station, const GcsConfig& config, const ConsoleOptions& options);

}  // namespace skytrack::gcs
