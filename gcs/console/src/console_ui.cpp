#include <unistd.h>

#include <csignal>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "screen.hpp"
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
  void on_button(ButtonAction b);
  void refresh_frame();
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

  // The frame on screen: decoded once per new frame, re-rendered when the overlay or pane changes.
  std::optional<ShownFrame> shown_;
  cv::Mat decoded_;
  CellGrid grid_;
  std::uint32_t decoded_id_ = 0;
  bool have_decoded_ = false;

  // Sixel mode: the image is rendered (and so sent to the terminal) only when what it shows changes —
  // a new frame, the operator's selection box, the pane or cell size. The tracker overlay drawn in is
  // the one of the moment the frame arrived; the status pane has the live numbers.
  struct SixelKey {
    std::uint32_t frame_id = 0;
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
                 [&](const action::Select& s) { gs.select(s.frame_id, s.box, s.frame_w, s.frame_h); },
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

void Console::refresh_frame() {
  const auto& latest = station_.station().latest_frame();
  if (latest && (!have_decoded_ || latest->header.frame_id != decoded_id_)) {
    cv::Mat img = cv::imdecode(cv::Mat(1, static_cast<int>(latest->jpeg.size()), CV_8UC1,
                                       const_cast<std::uint8_t*>(latest->jpeg.data())),
                               cv::IMREAD_COLOR);
    decoded_id_ = latest->header.frame_id;
    have_decoded_ = !img.empty();
    if (have_decoded_) {
      decoded_ = img;
      shown_ = ShownFrame{latest->header.frame_id, img.cols, img.rows};
    }
  }
  if (!have_decoded_) return;
  const auto [cols, rows] = screen_.frame_pane();
  const SixelKey key{decoded_id_, controller_.selection_box(), cols, rows, screen_.cell_pixels()};
  const bool sixel_due = graphics_.sixel && key != sixel_key_;
  if (graphics_.sixel && !sixel_due && !view_) return;
  cv::Mat canvas = decoded_.clone();
  FrameOverlay o = overlay_from(station_.station().view().tracker, canvas.cols, canvas.rows);
  o.selection = controller_.selection_box();
  draw_overlay(canvas, o);
  if (sixel_due) {
    sixel_ = renderer_.render_sixel(canvas, cols, rows, key.cell);
    sixel_key_ = key;
    ++sixel_generation_;
  } else if (!graphics_.sixel) {
    grid_ = renderer_.render(canvas, cols, rows);
  }
  if (view_) view_->show(canvas, *shown_);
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
  in.joystick = joystick_line(joystick_ != nullptr, stick_, stick_rates_);
  in.session = station_.session().folder().filename().string();
  in.message = message_;
  in.setpoints_sent = station_.station().setpoints_sent();
  screen_.draw(in);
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
    if (view_) {
      if (auto s = view_->poll()) apply(*s);
    }
    if (now - last_draw >= redraw_every) {
      last_draw = now;
      refresh_frame();
      draw();
    }
  }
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
