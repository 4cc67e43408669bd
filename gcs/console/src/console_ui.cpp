#include <unistd.h>

#include <csignal>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "screen.hpp"
#include <fmt/format.h>

#include "skytrack/gcs/client/live_video.hpp"
#include "skytrack/gcs/console/console.hpp"
#include "skytrack/gcs/console/terminal_graphics.hpp"
#include "skytrack/gcs/joystick/sdl_joystick.hpp"
#include "skytrack/gcs/mission/runner.hpp"
#include "skytrack/shared/overloaded.hpp"
#include "view_window.hpp"

namespace skytrack::gcs {

namespace {

using namespace std::chrono_literals;

std::string joystick_line(bool open, const JoystickSample& s, const ManualRates& r) {
  if (!open) return "off";
  if (!s.connected) return "none";
  char b[96];
  std::snprintf(b, sizeof b, "%.16s p %+.2f y %+.2f", s.name.c_str(), r.pitch, r.yaw);
  return b;
}

class Console {
 public:
  Console(Station& station, const GcsConfig& config, const ConsoleOptions& options)
      : station_{station},
        config_{config},
        options_{options},
        // Before ncurses takes the terminal: the answer to a device-attributes query must not reach it.
        graphics_{choose_graphics(config.console.graphics, process_environment(),
                                  [] { return query_da1(STDIN_FILENO, STDOUT_FILENO, 300ms); })},
        screen_{graphics_.sixel},
        controller_{config.console.select_box_px, config.console.jog_rate,
                    std::chrono::milliseconds{config.console.jog_hold_ms}},
        interpreter_{config.joystick},
        renderer_{screen_.colours(), screen_.unicode()} {}

  int run();

 private:
  void apply(const ConsoleAction& a);
  void select(const action::Select& s);
  void on_button(ButtonAction b);
  void pick_picture();
  [[nodiscard]] cv::Mat canvas() const;
  void refresh_view();
  void refresh_frame();
  void note_shown();
  void report_live_video();
  void draw();

  Station& station_;
  GcsConfig config_;
  ConsoleOptions options_;
  GraphicsChoice graphics_;
  Screen screen_;
  ConsoleController controller_;
  StickInterpreter interpreter_;
  FrameRenderer renderer_;
  std::unique_ptr<SdlJoystick> joystick_;
  JoystickSample stick_;
  ManualRates stick_rates_;
  std::unique_ptr<ViewWindow> view_;
  bool quit_ = false;
  std::string message_;

  // The live stream (unless video.source is off) and its newest picture.
  std::unique_ptr<LiveVideo> live_;
  std::optional<LiveFrame> live_frame_;
  bool live_frame_new_ = false;
  bool live_frame_noted_ = true;  // its capture → shown latency counted

  // The picture on screen — the newest live one while the stream plays, else the newest sampled frame
  // (decoded once); it stays while the operator places a selection box on it. `picture_` counts the changes.
  std::optional<ShownFrame> shown_;
  cv::Mat decoded_;
  CellGrid grid_;
  std::uint32_t decoded_id_ = 0;
  bool have_decoded_ = false;
  bool showing_live_ = false;
  std::uint64_t picture_ = 0;
  std::uint64_t view_picture_ = 0;  // the picture the --view window has

  // Sixel mode: the image is rendered (and so sent to the terminal) only when what it shows changes —
  // a new frame, the operator's selection box, the pane or cell size. The tracker overlay drawn in is
  // the one of the moment the frame arrived; the status pane has the live numbers.
  struct SixelKey {
    std::uint64_t picture = 0;
    std::optional<PixelRect> selection;
    int cols = 0, rows = 0;
    CellPixels cell;
    friend bool operator==(const SixelKey&, const SixelKey&) = default;
  };
  std::optional<SixelKey> sixel_key_;
  SixelImage sixel_;
  std::uint64_t sixel_generation_ = 0;
};

void Console::apply(const ConsoleAction& a) {
  auto& gs = station_.station();
  std::visit(Overloaded{
                 [&](const action::Quit&) { quit_ = true; },
                 [&](const action::Centre&) { gs.centre_gimbal(); },
                 [&](const action::TrackCentre&) { gs.track_point(0.5, 0.5, 0.05); },
                 [&](const action::StopTracking&) { gs.stop_tracking(); },
                 [&](const action::Select& s) { select(s); },
                 [&](const action::Upload& u) {
                   auto img = load_template_image(u.path);
                   if (!img) {
                     message_ = img.error();
                     gs.event("upload refused: " + img.error());
                     return;
                   }
                   if (auto r = gs.upload_template(std::move(*img)); !r) message_ = r.error();
                 },
                 [&](const action::ListParams&) { gs.request_parameters(); },
                 [&](const action::ReadParam& r) { gs.read_parameter(r.name); },
                 [&](const action::SetParam& s) { gs.set_parameter(s.name, s.value); },
                 [&](const action::Message& m) { message_ = m.text; },
             },
             a);
}

void Console::select(const action::Select& s) {
  auto& gs = station_.station();
  if (s.has_frame_id) {
    gs.select(s.frame_id, s.box, s.frame_w, s.frame_h);
    return;
  }
  // A live picture without the payload's stamp names no frame: the standard command, which the payload
  // applies to the frame it holds when the command arrives.
  const double w = std::max(1, s.frame_w), h = std::max(1, s.frame_h);
  gs.event("selection on an unstamped live picture: sent as CAMERA_TRACK_RECTANGLE (the payload's current frame)");
  gs.track_rectangle(s.box.x / w, s.box.y / h, (s.box.x + s.box.w) / w, (s.box.y + s.box.h) / h);
}

void Console::on_button(ButtonAction b) {
  switch (b) {
    case ButtonAction::track: apply(action::TrackCentre{}); break;
    case ButtonAction::stop: apply(action::StopTracking{}); break;
    case ButtonAction::centre: apply(action::Centre{}); break;
    case ButtonAction::select: {
      // First press places the box, the second confirms it.
      const auto now = station_.clock().now();
      const KeyPress k = controller_.mode() == ConsoleMode::select ? KeyPress{Key::enter, 0} : KeyPress{Key::character, 's'};
      for (const auto& a : controller_.on_key(k, shown_, now)) apply(a);
      break;
    }
  }
}

void Console::pick_picture() {
  if (live_) {
    live_->update(station_.station().view());
    if (auto f = live_->take()) {
      live_frame_ = std::move(*f);
      live_frame_new_ = true;
    }
  }
  if (controller_.mode() == ConsoleMode::select) return;  // the box refers to the picture on screen: keep it
  if (live_ && live_->playing() && live_frame_) {
    if (!live_frame_new_ && showing_live_) return;
    live_frame_new_ = false;
    const auto& f = *live_frame_;
    decoded_ = f.image;
    shown_ = ShownFrame{f.frame_id.value_or(0), f.image.cols, f.image.rows, true, f.frame_id.has_value()};
    have_decoded_ = showing_live_ = true;
    live_frame_noted_ = false;
    ++picture_;
    return;
  }
  const auto& latest = station_.station().latest_frame();
  if (latest && (!have_decoded_ || showing_live_ || latest->header.frame_id != decoded_id_)) {
    cv::Mat img = cv::imdecode(cv::Mat(1, static_cast<int>(latest->jpeg.size()), CV_8UC1,
                                       const_cast<std::uint8_t*>(latest->jpeg.data())),
                               cv::IMREAD_COLOR);
    decoded_id_ = latest->header.frame_id;
    showing_live_ = false;
    have_decoded_ = !img.empty();
    if (have_decoded_) {
      decoded_ = img;
      shown_ = ShownFrame{latest->header.frame_id, img.cols, img.rows};
      ++picture_;
    }
  } else if (showing_live_) {  // the stream stopped and no sampled frame has come yet
    showing_live_ = have_decoded_ = false;
    shown_.reset();
    ++picture_;
  }
}

cv::Mat Console::canvas() const {
  cv::Mat canvas = decoded_.clone();
  FrameOverlay o = overlay_from(station_.station().view().tracker, canvas.cols, canvas.rows);
  o.selection = controller_.selection_box();
  draw_overlay(canvas, o);
  return canvas;
}

// The --view window gets every new picture at once (live video at its own rate), the terminal at redraw time.
void Console::refresh_view() {
  if (!view_ || !have_decoded_ || view_picture_ == picture_) return;
  view_picture_ = picture_;
  view_->show(canvas(), *shown_);
  note_shown();
}

void Console::refresh_frame() {
  if (!have_decoded_) {
    grid_ = {};
    sixel_ = {};
    return;
  }
  const auto [cols, rows] = screen_.frame_pane();
  const SixelKey key{picture_, controller_.selection_box(), cols, rows, screen_.cell_pixels()};
  const bool sixel_due = graphics_.sixel && key != sixel_key_;
  if (graphics_.sixel && !sixel_due) return;
  const cv::Mat c = canvas();
  if (sixel_due) {
    sixel_ = renderer_.render_sixel(c, cols, rows, key.cell);
    sixel_key_ = key;
    ++sixel_generation_;
  } else {
    grid_ = renderer_.render(c, cols, rows);
  }
}

void Console::note_shown() {
  if (!showing_live_ || live_frame_noted_ || !live_frame_) return;
  live_frame_noted_ = true;
  live_->note_shown(*live_frame_, station_.clock().wall_now());
}

void Console::draw() {
  DrawInput in;
  in.view = &station_.station().view();
  in.controller = &controller_;
  in.frame = &grid_;
  if (graphics_.sixel) {
    in.sixel = &sixel_;
    in.sixel_generation = sixel_generation_;
  }
  in.shown = shown_;
  in.video = live_ ? live_->status() : std::string{"off: sampled frames"};
  in.joystick = joystick_line(joystick_ != nullptr, stick_, stick_rates_);
  in.session = station_.session().folder().filename().string();
  in.message = message_;
  in.setpoints_sent = station_.station().setpoints_sent();
  screen_.draw(in);
  if (have_decoded_) note_shown();
}

// One line for the session's events.log when the console closes: what the live video did, and how long a
// picture took from the payload's capture to this screen.
void Console::report_live_video() {
  const auto st = live_->stats();
  const auto l = live_->latency();
  station_.station().event(fmt::format(
      "live video: {} pictures decoded ({} unstamped, {} too large, {} replaced before the loop took them), "
      "{} drawn; capture -> drawn median {:.1f} ms, p95 {:.1f} ms, max {:.1f} ms",
      st.decoded, st.unstamped, st.oversize, st.superseded, l.frames, l.median_ms, l.p95_ms, l.max_ms));
}

int Console::run() {
  auto signals = link::SignalWatcher::create(station_.loop(), {SIGINT, SIGTERM}, [this](int) { quit_ = true; });
  station_.station().event("console graphics: " + graphics_.reason);
  if (options_.joystick && config_.joystick.enabled) {
    auto j = SdlJoystick::open(config_.joystick.device);
    if (j) {
      joystick_ = std::move(*j);
    } else {
      station_.station().event("joystick unavailable: " + j.error());
    }
  }
  if (options_.view) view_ = std::make_unique<ViewWindow>("skytrack-gcs view");
  if (config_.video.source.kind != VideoSourceKind::off) {
    live_ = std::make_unique<LiveVideo>(config_.video, station_.clock(),
                                        [this](const std::string& text) { station_.station().event(text); });
  } else {
    station_.station().event("live video off (video.source: off): sampled frames only");
  }
  const auto redraw_every = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>{1.0 / std::max(1.0, options_.redraw_hz)});
  MonoTime last_draw{};
  while (!quit_) {
    station_.spin(std::chrono::milliseconds{10});
    const MonoTime now = station_.clock().now();
    while (auto k = screen_.read_key()) {
      if (k->key != Key::character || controller_.mode() != ConsoleMode::normal) message_.clear();
      for (const auto& a : controller_.on_key(*k, shown_, now)) apply(a);
    }
    if (joystick_) {
      stick_ = joystick_->poll();
      if (auto e = joystick_->take_event(); !e.empty()) station_.station().event(e);
      auto out = interpreter_.interpret(stick_);
      stick_rates_ = out.rates;
      for (auto b : out.actions) on_button(b);
    }
    const ManualRates keys = controller_.jog_rates(now);
    station_.station().set_manual_rates(stick_rates_.centred() ? keys : stick_rates_);
    pick_picture();
    if (view_) {
      refresh_view();
      if (auto s = view_->poll()) apply(*s);
    }
    if (now - last_draw >= redraw_every) {
      last_draw = now;
      refresh_frame();
      draw();
    }
  }
  if (live_) report_live_video();
  station_.station().set_manual_rates({});
  station_.spin_until([] { return false; }, std::chrono::milliseconds{100});  // the zero setpoint leaves
  return 0;
}

}  // namespace

int run_console(Station& station, const GcsConfig& config, const ConsoleOptions& options) {
  Console console{station, config, options};
  return console.run();
}

}  // namespace skytrack::gcs
