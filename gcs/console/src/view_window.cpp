#include "view_window.hpp"

#include <opencv2/highgui.hpp>
#include <opencv2/imgproc.hpp>

namespace skytrack::gcs {

ViewWindow::ViewWindow(std::string name) : name_{std::move(name)} {
  cv::namedWindow(name_, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
  cv::setMouseCallback(name_, &ViewWindow::on_mouse, this);
}

ViewWindow::~ViewWindow() { cv::destroyWindow(name_); }

void ViewWindow::on_mouse(int event, int x, int y, int, void* p) {
  auto* self = static_cast<ViewWindow*>(p);
  if (event == cv::EVENT_LBUTTONDOWN) {
    self->dragging_ = true;
    self->start_ = self->current_ = {x, y};
  } else if (event == cv::EVENT_MOUSEMOVE && self->dragging_) {
    self->current_ = {x, y};
  } else if (event == cv::EVENT_LBUTTONUP && self->dragging_) {
    self->dragging_ = false;
    self->current_ = {x, y};
    const cv::Rect r = cv::Rect{self->start_, self->current_} &
                       cv::Rect{0, 0, self->frame_.width, self->frame_.height};
    if (r.width >= 4 && r.height >= 4) {
      self->done_ = action::Select{self->frame_.frame_id, PixelRect{r.x, r.y, r.width, r.height}, self->frame_.width,
                                   self->frame_.height, self->frame_.has_frame_id};
    }
  }
}

void ViewWindow::show(const cv::Mat& bgr, const ShownFrame& frame) {
  if (dragging_) return;  // keep the frame the operator is drawing on
  shown_ = bgr.clone();
  frame_ = frame;
}

std::optional<action::Select> ViewWindow::poll() {
  if (!shown_.empty()) {
    cv::Mat canvas = shown_.clone();
    if (dragging_) cv::rectangle(canvas, cv::Rect{start_, current_}, cv::Scalar{255, 0, 200}, 1);
    cv::imshow(name_, canvas);
  }
  cv::waitKey(1);
  return std::exchange(done_, std::nullopt);
}

}  // namespace skytrack::gcs
