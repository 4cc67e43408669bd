// The frame loop's template path: a selection cut from a buffered frame, CAMERA_TRACK_RECTANGLE/POINT on
// the current frame, and a stored or uploaded patch, which may say where it was cut (TemplatePlacement):
// the ground station's fallback when the selected frame has left the ring. How a selection becomes a
// template, end to end: gcs GroundStation::select → SKYTRACK_TRACK_SELECTION → PayloadStation::on_selection →
// apply_selection (ring hit: cut here) | UNKNOWN_FRAME → the ground cuts the patch from its own JPEG
// (gcs selection_fallback) → SKYTRACK_TEMPLATE_BEGIN with frame id + box → finish_template →
// apply_template → start_placed (Kalman prior at the box, moved by the gimbal since).
#include <skytrack/payload/frame_loop.hpp>

#include <opencv2/imgproc.hpp>

#include <cstdio>

namespace skytrack::payload {
namespace {

// Templates are initialised this long before the frame they come from, so that update() on that
// very frame (or any later one) sees increasing time.
constexpr double init_lead_s = 1e-3;

std::string size_text(const cv::Size& s, TemplateSource src) {
  return std::to_string(s.width) + "x" + std::to_string(s.height) + " (" + std::string{to_string(src)} + ")";
}

// The patch in the frame's pixel type, since the tracker matches like with like.
cv::Mat like_frame(const cv::Mat& patch, const cv::Mat& frame) {
  if (patch.channels() == frame.channels()) return patch;
  cv::Mat out;
  cv::cvtColor(patch, out, frame.channels() == 3 ? cv::COLOR_GRAY2BGR : cv::COLOR_BGR2GRAY);
  return out;
}

}  // namespace

protocol::SkytrackSelectionStatus to_outcome(SelectionError e) {
  switch (e) {
    case SelectionError::unknown_frame: return protocol::SkytrackSelectionStatus::UNKNOWN_FRAME;
    case SelectionError::outside_frame: return protocol::SkytrackSelectionStatus::OUT_OF_FRAME;
    case SelectionError::too_small: return protocol::SkytrackSelectionStatus::TOO_SMALL;
    case SelectionError::too_large: return protocol::SkytrackSelectionStatus::TOO_LARGE;
    case SelectionError::zero_variance: return protocol::SkytrackSelectionStatus::ZERO_VARIANCE;
  }
  return protocol::SkytrackSelectionStatus::REJECTED;
}

bool FrameLoop::start_on_frame(const cv::Mat& image, const cv::Rect& box, MonoTime capture, TemplateSource source) {
  tracking::Tracker fresh{settings_.tracker};
  auto ok = fresh.init(image, box, t_s(capture) - init_lead_s);
  if (!ok) {
    emit(StatusDone{make_event(EventKind::template_rejected, tracking::to_string(ok.error()))});
    return false;
  }
  adopt(std::move(fresh), source, box.size());
  return true;
}

void FrameLoop::apply_selection(const SelectRequest& r, const camera::Frame& current) {
  const auto reject = [&](protocol::SkytrackSelectionStatus o, std::string_view why) {
    emit(SelectionDone{r.reply, r.request_id, r.frame_id, o});
    emit(StatusDone{make_event(EventKind::template_rejected, why)});
  };
  if ((r.frame_width > 0 && r.frame_width != current.image.cols) ||
      (r.frame_height > 0 && r.frame_height != current.image.rows)) {
    reject(protocol::SkytrackSelectionStatus::OUT_OF_FRAME, "frame size differs from the camera's");
    return;
  }
  const auto source = ring_.find(r.frame_id);
  const gimbal::Attitude now_att = last_capture_attitude_.value_or(driver_.attitude());
  cv::Point2d shift{0, 0};
  if (source) {
    gimbal::Attitude then;
    then.pan_rad = source->pan_rad;
    then.tilt_rad = source->tilt_rad;
    shift = image_shift(then, now_att);
  }
  const auto cut = cut_selection(ring_, r.frame_id, r.box, current.capture_time, current.image.size(), shift,
                                 settings_.selection);
  if (!cut) {
    reject(to_outcome(cut.error()), to_string(cut.error()));
    return;
  }
  // The template comes from the frame the operator saw; the tracker then predicts across the
  // elapsed time (its window grows with it) and is told how far the gimbal moved the scene since.
  if (!start_on_frame(source->image, cut->box, source->capture_time, TemplateSource::selection)) {
    emit(SelectionDone{r.reply, r.request_id, r.frame_id, protocol::SkytrackSelectionStatus::REJECTED});
    return;
  }
  last_capture_attitude_ = gimbal::Attitude{source->pan_rad, source->tilt_rad, 0, 0, source->capture_time, true};
  // Old enough that the target may be anywhere (the window SelectionRules allow covers most of the frame):
  // the best match in the whole frame, not the best one around a place it has long left.
  if (covers_most_of(cut->search_window, current.image.size())) tracker_.redetect_next();
  emit(SelectionDone{r.reply, r.request_id, r.frame_id, protocol::SkytrackSelectionStatus::ACCEPTED});
}

void FrameLoop::apply_track_command(const TrackCommandRequest& r, const camera::Frame& current) {
  const double w = current.image.cols;
  const double h = current.image.rows;
  cv::Rect2d box;
  if (const auto* p = std::get_if<TrackPoint>(&r.what)) {
    const double side = p->radius > 0 ? 2.0 * p->radius * w : settings_.track_point_side_px;
    box = {p->x * w - side / 2, p->y * h - side / 2, side, side};
  } else {
    const auto& q = std::get<TrackRectangle>(r.what);
    box = {q.x0 * w, q.y0 * h, (q.x1 - q.x0) * w, (q.y1 - q.y0) * h};
  }
  const cv::Rect px = cv::Rect{static_cast<int>(std::lround(box.x)), static_cast<int>(std::lround(box.y)),
                               static_cast<int>(std::lround(box.width)), static_cast<int>(std::lround(box.height))} &
                      cv::Rect{0, 0, current.image.cols, current.image.rows};
  if (auto bad = check_template(px.area() > 0 ? current.image(px) : cv::Mat{}, current.image.size(),
                                settings_.selection)) {
    emit(StatusDone{make_event(EventKind::template_rejected, to_string(*bad))});
    emit(CommandDone{r.reply, r.command, protocol::MavResult::FAILED});
    return;
  }
  const bool ok = start_on_frame(current.image, px, current.capture_time, TemplateSource::track_command);
  emit(CommandDone{r.reply, r.command, ok ? protocol::MavResult::ACCEPTED : protocol::MavResult::FAILED});
}

void FrameLoop::adopt(tracking::Tracker fresh, TemplateSource source, cv::Size size, std::string_view detail) {
  tracker_ = std::move(fresh);
  tracker_ready_ = true;
  last_result_.reset();
  mode_.engage(source);
  manual_.release();
  law_.reset();
  emit(StatusDone{make_event(EventKind::template_accepted, size_text(size, source) + std::string{detail})});
}

void FrameLoop::apply_template(const TemplateRequest& r, const camera::Frame* current) {
  if (current == nullptr) return;  // (deferred by step() until a frame exists)
  const cv::Mat& patch = r.patch;  // at the camera's scale (PayloadStation::finish_template scales a placed patch)
  if (auto bad = check_template(patch, current->image.size(), settings_.selection)) {
    emit(StatusDone{make_event(EventKind::template_rejected, to_string(*bad))});
    return;
  }
  if (!r.start) return;
  if (r.placement && start_placed(patch, *r.placement, *current, r.source)) return;
  tracking::Tracker fresh{settings_.tracker};
  auto ok = fresh.init_from_template(like_frame(patch, current->image), t_s(current->capture_time) - init_lead_s);
  if (!ok) {
    emit(StatusDone{make_event(EventKind::template_rejected, tracking::to_string(ok.error()))});
    return;
  }
  adopt(std::move(fresh), r.source, patch.size());
}

bool FrameLoop::start_placed(const cv::Mat& patch, const TemplatePlacement& at, const camera::Frame& current,
                             TemplateSource source) {
  const cv::Rect frame_rect{0, 0, current.image.cols, current.image.rows};
  if ((at.box & frame_rect).area() < at.box.area() / 2) return false;  // not a place in this camera: search all
  // When and from where that frame was taken (its image may be gone; this is remembered longer).
  const auto ring_frame = ring_.find(at.frame_id);
  std::optional<FrameMeta> meta = history_.find(at.frame_id);
  if (ring_frame) meta = FrameMeta{ring_frame->id, ring_frame->capture_time, ring_frame->pan_rad, ring_frame->tilt_rad};
  const gimbal::Attitude now_att = last_capture_attitude_.value_or(driver_.attitude());
  cv::Point2d shift{0, 0};
  double age_s = 0.0;
  if (meta) {
    gimbal::Attitude then;
    then.pan_rad = meta->pan_rad;
    then.tilt_rad = meta->tilt_rad;
    shift = image_shift(then, now_att);
    age_s = std::max(0.0, seconds_between(meta->capture_time, current.capture_time));
  }
  const bool anywhere = covers_most_of(search_window_for(at.box, age_s, shift, current.image.size(), settings_.selection),
                                       current.image.size());
  if (ring_frame && (at.box & frame_rect) == at.box) {
    // Still buffered after all: cut from the payload's own full-resolution copy, as a selection would.
    if (start_on_frame(ring_frame->image, at.box, ring_frame->capture_time, source)) {
      last_capture_attitude_ = gimbal::Attitude{meta->pan_rad, meta->tilt_rad, 0, 0, meta->capture_time, true};
      if (anywhere) tracker_.redetect_next();
    }
    return true;
  }
  if (anywhere) return false;  // the target may be anywhere by now: the whole-frame search (apply_template)
  // The filter starts at the box then and predicts across the time since, and the first update adds how
  // far the gimbal has moved the scene since (last_capture_attitude_), as for a late selection.
  const MonoTime then = meta ? meta->capture_time : current.capture_time;
  tracking::Tracker fresh{settings_.tracker};
  const cv::Point2d centre{at.box.x + at.box.width / 2.0, at.box.y + at.box.height / 2.0};
  auto ok = fresh.init_from_template(like_frame(patch, current.image), t_s(then) - init_lead_s, centre);
  if (!ok) {
    emit(StatusDone{make_event(EventKind::template_rejected, tracking::to_string(ok.error()))});
    return true;
  }
  // Its first search: around the place, as far as the target can have gone (the speed bound, not the
  // filter's covariance, which over seconds covers the frame).
  const double margin = search_margin_for(age_s, settings_.selection);
  fresh.limit_next_margin(margin);
  char detail[32];  // the event is one STATUSTEXT (50 bytes): "placed ±N px" = its first search's margin
  std::snprintf(detail, sizeof detail, " placed ±%.0fpx", margin);
  adopt(std::move(fresh), source, patch.size(), detail);
  if (meta) last_capture_attitude_ = gimbal::Attitude{meta->pan_rad, meta->tilt_rad, 0, 0, meta->capture_time, true};
  return true;
}

}  // namespace skytrack::payload
