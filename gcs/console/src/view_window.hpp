#pragma once
// `console --view`: an OpenCV highgui window showing the live frames with the overlay, where the
// operator drags a box with the mouse (as the paper's ground station did). Non-blocking: poll() pumps
// the GUI for 1 ms; a finished drag comes back as a selection in the shown frame's pixels (the window
// is WINDOW_GUI_NORMAL | WINDOW_AUTOSIZE, so window pixels are image pixels).
#include <optional>
#include <opencv2/core.hpp>
#include <string>

#include "skytrack/gcs/console/controller.hpp"

namespace skytrack::gcs {

class ViewWindow {
 public:
  explicit ViewWindow(std::string name);
  ~ViewWindow();
  ViewWindow(const ViewWindow&) = delete;
  ViewWindow& operator=(const ViewWindow&) = delete;

  void show(const cv::Mat& bgr_with_overlay, const ShownFrame& frame);
  // Pumps GUI events; a completed drag (at least 4x4 px) → the selection.
  [[nodiscard]] std::optional<action::Select> poll();

 private:
  static void on_mouse(int event, int x, int y, int flags, void* self);
  std::string name_;
  cv::Mat shown_;
  ShownFrame frame_;
  bool dragging_ = false;
  cv::Point start_, current_;
  std::optional<action::Select> done_;
};

}  // namespace skytrack::gcs
