#include <langinfo.h>
#include <ncurses.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <clocale>
#include <cmath>
#include <cstring>
#include <fmt/format.h>

#include "screen.hpp"
#include "skytrack/gcs/client/uplink_budget.hpp"

namespace skytrack::gcs {

namespace {
constexpr int kStatusWidth = 38;
constexpr int kEventRows = 6;

template <class... A>
std::string fmt(fmt::format_string<A...> f, A&&... a) {
  return fmt::format(f, std::forward<A>(a)...);
}
}  // namespace

std::vector<std::string> rx_signing_lines(const LinkView& l) {
  if (!l.rx_verified) return {" rx not verified (no key)"};
  const auto& s = l.rx_signing;
  std::vector<std::string> out{" rx verified " + std::to_string(s.accepted_signed) + " signed " +
                               std::to_string(s.accepted_unsigned) + " unsig"};
  if (s.rejected() > 0) {
    std::string why;
    const std::pair<const char*, std::uint64_t> reasons[] = {{"badsig", s.bad_signature},
                                                              {"replay", s.replay},
                                                              {"unsig", s.unsigned_frame},
                                                              {"old", s.too_old + s.too_many_streams}};
    for (const auto& [name, n] : reasons) {
      if (n > 0) why += std::string{" "} + name + " " + std::to_string(n);
    }
    out.push_back(" rx refused " + std::to_string(s.rejected()));
    out.push_back(" " + why);
  }
  if (!l.rx_require_signed && s.accepted_unsigned > 0) out.emplace_back(" DOWNLINK UNSIGNED");
  return out;
}

Screen::Screen(bool sixel) : sixel_{sixel} {
  std::setlocale(LC_ALL, "");
  unicode_ = std::strcmp(nl_langinfo(CODESET), "UTF-8") == 0;
  initscr();
  cbreak();
  noecho();
  nonl();
  keypad(stdscr, TRUE);
  nodelay(stdscr, TRUE);
  set_escdelay(25);
  curs_set(0);
  if (sixel_) {
    // ncurses must not shift cells sideways or scroll lines: the image under them would move wrongly.
    idlok(stdscr, FALSE);
    idcok(stdscr, FALSE);
  }
  if (has_colors()) {
    start_color();
    use_default_colors();
    if (COLORS >= 16 && COLOR_PAIRS >= 16 * 16 + 1) {
      palette_ = 16;
      colours_ = CellColours::indexed16;
    } else if (COLORS >= 8 && COLOR_PAIRS >= 8 * 8 + 1) {
      palette_ = 8;
      colours_ = CellColours::indexed8;
    }
    for (int fg = 0; fg < palette_; ++fg) {
      for (int bg = 0; bg < palette_; ++bg) init_pair(static_cast<short>(1 + fg * palette_ + bg), static_cast<short>(fg), static_cast<short>(bg));
    }
  }
}

Screen::~Screen() { endwin(); }

int Screen::pair(int fg, int bg) const {
  // libchafa leaves a colour unset (-1) where the cell does not show it (the foreground of a space):
  // the other one stands in, so the cell keeps the colour it does show.
  if (fg < 0) fg = bg;
  if (bg < 0) bg = fg;
  if (palette_ == 0 || fg < 0) return 0;
  return 1 + (fg % palette_) * palette_ + (bg % palette_);
}

CellPixels Screen::cell_pixels() const {
  winsize ws{};
  CellPixels c;
  if (::ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0 && ws.ws_row > 0 && ws.ws_xpixel >= ws.ws_col &&
      ws.ws_ypixel >= ws.ws_row) {
    c.width = ws.ws_xpixel / ws.ws_col;
    c.height = ws.ws_ypixel / ws.ws_row;
  }
  return c;
}

void Screen::write_sixel(const SixelImage& image, int top, int left) {
  std::string out = "\0337\033[" + std::to_string(top + 1) + ";" + std::to_string(left + 1) + "H";
  out += image.data;
  out += "\0338";
  std::size_t done = 0;
  while (done < out.size()) {
    const ssize_t n = ::write(STDOUT_FILENO, out.data() + done, out.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else if (n < 0 && errno == EAGAIN) {
      pollfd p{STDOUT_FILENO, POLLOUT, 0};
      if (::poll(&p, 1, 1000) <= 0) return;  // a terminal that stopped reading: give this image up
    } else {
      return;
    }
  }
}

std::pair<int, int> Screen::frame_pane() const {
  return {std::max(10, COLS - kStatusWidth - 1), std::max(4, LINES - kEventRows - 3)};
}

std::optional<KeyPress> Screen::read_key() {
  const int c = getch();
  if (c == ERR) return std::nullopt;
  switch (c) {
    case KEY_UP: return KeyPress{Key::up, 0};
    case KEY_DOWN: return KeyPress{Key::down, 0};
    case KEY_LEFT: return KeyPress{Key::left, 0};
    case KEY_RIGHT: return KeyPress{Key::right, 0};
    case KEY_ENTER: case '\n': case '\r': return KeyPress{Key::enter, 0};
    case 27: return KeyPress{Key::escape, 0};
    case KEY_BACKSPACE: case 127: case 8: return KeyPress{Key::backspace, 0};
    default:
      if (c >= 32 && c < 127) return KeyPress{Key::character, static_cast<char>(c)};
      return KeyPress{Key::character, 0};
  }
}

void Screen::draw_frame(const CellGrid& g, int top, int left) {
  for (int y = 0; y < g.rows; ++y) {
    move(top + y, left);
    for (int x = 0; x < g.cols; ++x) {
      const Cell& c = g.at(x, y);
      const int p = pair(c.fg, c.bg);
      if (unicode_) {
        wchar_t w[2] = {static_cast<wchar_t>(c.ch), 0};
        cchar_t cc;
        setcchar(&cc, w, A_NORMAL, static_cast<short>(p), nullptr);
        add_wch(&cc);
      } else {
        const chtype ch = c.ch < 128 && c.ch >= 32 ? static_cast<chtype>(c.ch) : ' ';
        addch(ch | static_cast<chtype>(COLOR_PAIR(p)));
      }
    }
  }
}

void Screen::draw_status(const DrawInput& in, int top, int left, int width, int height) {
  const PayloadView& v = *in.view;
  int row = top;
  auto line = [&](const std::string& text, bool bold = false) {
    if (row >= top + height) return;
    if (bold) attron(A_BOLD);
    mvaddnstr(row++, left, text.c_str(), width);
    if (bold) attroff(A_BOLD);
  };
  const auto& l = v.link;
  line("LINK", true);
  line(std::string{" downlink "} + (l.downlink_up ? "UP  " : "DOWN") + "  uplink " + (l.uplink_up ? "UP" : "DOWN"));
  line(" rtt " + (l.rtt_ms ? fmt("{:.1f} ms", *l.rtt_ms) : std::string{"-"}) + "  rx " + std::to_string(l.rx_frames) +
       " lost " + std::to_string(l.rx_lost) + " bad " + std::to_string(l.rx_bad));
  line(" frames " + std::to_string(l.images_received) + " received, " + std::to_string(l.images_dropped) + " lost");
  line(std::string{" signing "} + (l.signing ? "ON" : "OFF") + "  payload rejected " +
       std::to_string(l.payload_rx_rejected));
  for (const auto& text : rx_signing_lines(l)) line(text, text.find("UNSIGNED") != std::string::npos);
  line(" tx " + std::to_string(l.tx_frames) + " dropped " + std::to_string(l.tx_dropped) + " setpoints " +
       std::to_string(in.setpoints_sent));
  if (l.uplink_budget_bps > 0) {
    line(" uplink " + fmt("{:.0f}", l.uplink_budget_bps) + " bit/s used by class:");
    line("  " + share_line(l.uplink_budget_bps, l.uplink_class_bps));
  }
  const auto& t = v.tracker;
  line("TRACKER " + t.state, true);
  line(" mode " + t.mode + "  template " + t.template_source);
  line(" score " + fmt("{:.3f}", std::isfinite(t.score) ? t.score : 0.0) + "  rot " + fmt("{:.0f} deg", t.rotation_deg));
  line(" pos " + (std::isfinite(t.x_px) ? fmt("{:.1f}", t.x_px) + "," + fmt("{:.1f}", t.y_px) : std::string{"-"}) +
       "  err " + (std::isfinite(t.error_px()) ? fmt("{:.1f} px", t.error_px()) : std::string{"-"}));
  line(" window " + std::to_string(t.window.x) + "," + std::to_string(t.window.y) + " " + std::to_string(t.window.w) +
       "x" + std::to_string(t.window.h) + "  frame #" + std::to_string(t.frame_id));
  line("GIMBAL", true);
  line(" pitch " + fmt("{:.1f}", v.gimbal.pitch_deg) + " yaw " + fmt("{:.1f} deg", v.gimbal.yaw_deg));
  line(" rate p " + fmt("{:.1f}", v.gimbal.pitch_rate_degs) + " y " + fmt("{:.1f} deg/s", v.gimbal.yaw_rate_degs));
  line("PAYLOAD " + fmt("{:.1f} fps", t.fps) + "  latency " + fmt("{:.0f} ms", t.latency_ms), true);
  line("VIDEO " + in.video, true);
  if (!v.upload.state.empty()) {
    const int bar = 20;
    const int filled = v.upload.chunks_total > 0 ? bar * v.upload.chunks_acked / v.upload.chunks_total : 0;
    line("UPLOAD " + v.upload.state + " " + std::to_string(v.upload.chunks_acked) + "/" +
             std::to_string(v.upload.chunks_total),
         true);
    line(" [" + std::string(static_cast<std::size_t>(filled), '#') + std::string(static_cast<std::size_t>(bar - filled), '.') +
         "] resent " + std::to_string(v.upload.retransmissions));
  }
  line("JOYSTICK " + in.joystick, true);
  if (!v.params.empty()) {
    line("PARAMS " + std::to_string(v.params.size()) + "/" + std::to_string(v.param_count), true);
    for (const auto& [name, p] : v.params) line(" " + name + " = " + fmt("{:g}", p.value));
  }
}

void Screen::draw_events(const DrawInput& in, int top, int height) {
  mvhline(top, 0, ACS_HLINE, COLS);
  mvaddstr(top, 2, " events ");
  const auto& ev = in.view->events;
  const int n = std::min<int>(height - 1, static_cast<int>(ev.size()));
  for (int i = 0; i < n; ++i) {
    mvaddnstr(top + 1 + i, 1, ev[ev.size() - static_cast<std::size_t>(n) + static_cast<std::size_t>(i)].c_str(),
              COLS - 2);
  }
}

void Screen::draw(const DrawInput& in) {
  erase();
  attron(A_REVERSE);
  mvhline(0, 0, ' ', COLS);
  const std::string title = " skytrack-gcs  " + in.session + "   q quit  s select  u upload  p param  c centre";
  mvaddnstr(0, 0, title.c_str(), COLS);
  attroff(A_REVERSE);
  const auto [pane_cols, pane_rows] = frame_pane();
  const bool have_sixel = sixel_ && in.sixel != nullptr && !in.sixel->data.empty();
  if (have_sixel) {
    // The pane stays blank for ncurses; the image goes on top after refresh().
  } else if (in.frame != nullptr && in.frame->rows > 0) {
    draw_frame(*in.frame, 1, 0);
  } else {
    mvaddstr(2 + pane_rows / 2 - 1, std::max(0, pane_cols / 2 - 9), "waiting for frames");
  }
  if (in.shown) {
    const std::string id = in.shown->has_frame_id ? "#" + std::to_string(in.shown->frame_id) : std::string{"(unstamped)"};
    mvaddnstr(1 + pane_rows, 0, ("frame " + id + " " + std::to_string(in.shown->width) + "x" +
                                 std::to_string(in.shown->height) + (in.shown->live ? " live" : " sampled") +
                                 (have_sixel ? " [sixel]" : ""))
                                    .c_str(),
              pane_cols);
  }
  mvvline(1, pane_cols, ACS_VLINE, pane_rows + 1);
  draw_status(in, 1, pane_cols + 2, COLS - pane_cols - 2, pane_rows + 1);
  draw_events(in, pane_rows + 2, kEventRows);
  const auto& c = *in.controller;
  std::string bottom;
  if (c.mode() == ConsoleMode::normal) {
    bottom = in.message.empty() ? "arrows jog  c centre  t track centre  x stop  s select  u upload  p/l params"
                                : in.message;
  } else {
    bottom = c.prompt_label() + c.prompt_text();
  }
  attron(A_BOLD);
  mvaddnstr(LINES - 1, 0, bottom.c_str(), COLS);
  attroff(A_BOLD);
  const bool put_sixel = have_sixel && (sixel_shown_ != in.sixel_generation || sixel_at_cols_ != COLS ||
                                        sixel_at_lines_ != LINES);
  if (put_sixel && (sixel_rows_ > in.sixel->rows || sixel_cols_ > in.sixel->cols)) {
    wredrawln(stdscr, 1, sixel_rows_);  // the new image covers less: blank the old one's lines first
  }
  refresh();
  if (put_sixel) {
    write_sixel(*in.sixel, 1, 0);
    sixel_shown_ = in.sixel_generation;
    sixel_rows_ = in.sixel->rows;
    sixel_cols_ = in.sixel->cols;
    sixel_at_cols_ = COLS;
    sixel_at_lines_ = LINES;
  }
}

}  // namespace skytrack::gcs
