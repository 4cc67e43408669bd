#pragma once
// Does this terminal show sixel images? Decided once, before ncurses takes the terminal:
//
//   console.graphics / --graphics symbols|sixel  → that, whatever the terminal
//   auto:  inside tmux or screen                  → symbols (they do not pass sixels through)
//          libchafa's terminal database (chafa_term_db_detect on the environment, as chafa's own tool
//          does: TERM=mlterm, foot, TERM_PROGRAM=WezTerm, ...) has a sixel sequence → sixel
//          TERM names sixels (e.g. "...-sixel")    → sixel
//          the terminal's answer to Primary Device Attributes (ESC [ c) lists 4 → sixel
//          (xterm -ti vt340 and most emulators that draw sixels; the environment does not tell)
//          no answer, or no 4                      → symbols
#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "skytrack/gcs/client/config.hpp"

namespace skytrack::gcs {

struct GraphicsChoice {
  bool sixel = false;
  std::string reason;  // for the event log: why this way
};

// `environment`: "NAME=value" strings (environ). `probe_da1` is called only when the rest cannot tell; it
// returns the terminal's answer (or nullopt when there is none).
[[nodiscard]] GraphicsChoice choose_graphics(ConsoleGraphics requested, const std::vector<std::string>& environment,
                                             const std::function<std::optional<std::string>()>& probe_da1);

// "\x1b[?63;1;2;4;6;9;15;22c" → true: attribute 4 is sixel graphics.
[[nodiscard]] bool da1_has_sixel(std::string_view reply);

// Sends Primary Device Attributes on `out_fd` and reads the answer from `in_fd` (a terminal, switched to
// raw mode meanwhile and restored) until its final 'c' or `timeout`. Unanswered input is flushed so it
// never reaches the key handling. nullopt when in_fd is not a terminal or nothing came.
[[nodiscard]] std::optional<std::string> query_da1(int in_fd, int out_fd, std::chrono::milliseconds timeout);

// This process's environment as "NAME=value" strings.
[[nodiscard]] std::vector<std::string> process_environment();

}  // namespace skytrack::gcs
