#pragma once
// One running ground station: the event loop, the protocol logic, the links and the session folder,
// built together and wired so that every event, tracker status, frame and MAVLink frame is recorded.
// Used by `console` and `run`; owns everything it builds (STYLE.md 7).
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "skytrack/gcs/client/config.hpp"
#include "skytrack/gcs/client/ground_link.hpp"
#include "skytrack/gcs/client/ground_station.hpp"
#include "skytrack/gcs/session/session_writer.hpp"
#include "skytrack/shared/event_loop.hpp"

namespace skytrack::gcs {

// The overlay for a frame from the tracker's latest status (box, window; rotation). The tracker reports in
// the camera's pixels; sampled frames may be scaled down, so everything is scaled to image_w x image_h.
[[nodiscard]] FrameOverlay overlay_from(const TrackerView& tracker, int image_w, int image_h);
// telemetry.csv row from the view.
[[nodiscard]] TelemetryRow telemetry_row(const PayloadView& view, WallTime t);

class Station {
 public:
  // `session_folder` empty: a new folder under config.session.root named after the time and `kind`.
  [[nodiscard]] static expected<std::unique_ptr<Station>, std::string> open(const GcsConfig& config, const Clock& clock,
                                                                            const std::string& kind,
                                                                            std::filesystem::path session_folder = {});
  ~Station();

  [[nodiscard]] link::EventLoop& loop() { return *loop_; }
  [[nodiscard]] GroundStation& station() { return *station_; }
  [[nodiscard]] GroundLink& link() { return *link_; }
  [[nodiscard]] SessionWriter& session() { return *session_; }
  [[nodiscard]] const Clock& clock() const { return clock_; }
  // A second consumer of events (the console's pane, a mission's stdout).
  void set_on_event(std::function<void(const std::string&)> f) { on_event_ = std::move(f); }
  // Runs the loop for at most `max_wait` (one batch of events and timers).
  void spin(std::chrono::nanoseconds max_wait);
  // Runs the loop until `done()` is true or `timeout` passed; returns done().
  bool spin_until(const std::function<bool()>& done, std::chrono::nanoseconds timeout);

 private:
  Station(const GcsConfig& config, const Clock& clock) : config_{config}, clock_{clock} {}
  GcsConfig config_;
  const Clock& clock_;
  std::unique_ptr<link::EventLoop> loop_;
  std::unique_ptr<GroundStation> station_;
  std::unique_ptr<SessionWriter> session_;
  std::unique_ptr<GroundLink> link_;
  std::function<void(const std::string&)> on_event_;
};

}  // namespace skytrack::gcs
