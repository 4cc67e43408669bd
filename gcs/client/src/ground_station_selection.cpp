// GroundStation's selections: sent (and resent) until the payload answers, and the fallback to the
// paper's way when the answer is UNKNOWN_FRAME (selection_fallback.hpp): the ground cuts the patch from
// its own copy of the frame and uploads it with where it was cut.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ground_station_detail.hpp"
#include "skytrack/gcs/client/ground_station.hpp"

namespace skytrack::gcs {

namespace msg = protocol::msg;
using namespace std::chrono_literals;
using detail::short_name;

namespace {
constexpr auto kSelectionGiveUp = 30s;
constexpr auto kUnknownFrame = static_cast<std::uint8_t>(protocol::SkytrackSelectionStatus::UNKNOWN_FRAME);
}  // namespace

expected<transfer::TemplateImage, std::string> cut_patch(const SelectionSource& s) {
  if (s.jpeg.empty()) return unexpected(std::string{"no copy of the frame"});
  // The same JPEG was decoded when it arrived (session, console); its size is the frame header's.
  const cv::Mat buf(1, static_cast<int>(s.jpeg.size()), CV_8UC1, const_cast<std::uint8_t*>(s.jpeg.data()));
  const cv::Mat grey = cv::imdecode(buf, cv::IMREAD_GRAYSCALE);
  if (grey.empty()) return unexpected(std::string{"the frame's JPEG does not decode"});
  if (grey.cols != s.shown_w || grey.rows != s.shown_h) {
    return unexpected("the frame's JPEG is " + std::to_string(grey.cols) + "x" + std::to_string(grey.rows) +
                      ", its header said " + std::to_string(s.shown_w) + "x" + std::to_string(s.shown_h));
  }
  const cv::Rect box =
      cv::Rect{s.shown_box.x, s.shown_box.y, s.shown_box.w, s.shown_box.h} & cv::Rect{0, 0, grey.cols, grey.rows};
  if (box.area() <= 0) return unexpected(std::string{"the box is outside the frame"});
  const cv::Mat patch = grey(box).clone();  // continuous, row-major
  transfer::TemplateImage out;
  out.width = static_cast<std::uint16_t>(patch.cols);
  out.height = static_cast<std::uint16_t>(patch.rows);
  out.format = protocol::SkytrackPixelFormat::GREY8;
  out.bytes.assign(patch.datastart, patch.dataend);
  return out;
}

std::string SelectionOutcome::describe() const {
  if (!answered) return "no SKYTRACK_SELECTION_RESULT";
  std::string text = short_name(protocol::to_string(static_cast<protocol::SkytrackSelectionStatus>(result)),
                                "SKYTRACK_SELECTION_STATUS_");
  if (fell_back) text += upload_complete ? ", then the ground's patch uploaded (complete)" : ", then the ground's patch upload failed";
  if (!detail.empty()) text += " (" + detail + ")";
  return text;
}

std::uint16_t GroundStation::select(std::uint32_t frame_id, PixelRect box, int frame_w, int frame_h) {
  const std::uint16_t id = next_request_id_++;
  const PixelRect shown_box = box;  // as drawn, for the fallback's cut from the ground's own copy
  const int shown_w = frame_w, shown_h = frame_h;
  // The box is in the pixels of the frame as shown; sampled frames and the live stream may be scaled down from
  // the camera's, whose size CAMERA_INFORMATION (or else the tracker status) reports. The payload cuts from its
  // own full-size copy, so scale up.
  const bool told = view_.camera_width_px > 0 && view_.camera_height_px > 0;
  const int cam_w = told ? view_.camera_width_px : view_.tracker.frame_w;
  const int cam_h = told ? view_.camera_height_px : view_.tracker.frame_h;
  if (cam_w > 0 && cam_h > 0 && frame_w > 0 && frame_h > 0 && (cam_w != frame_w || cam_h != frame_h)) {
    const double sx = static_cast<double>(cam_w) / frame_w, sy = static_cast<double>(cam_h) / frame_h;
    box = PixelRect{static_cast<int>(std::lround(box.x * sx)), static_cast<int>(std::lround(box.y * sy)),
                    static_cast<int>(std::lround(box.w * sx)), static_cast<int>(std::lround(box.h * sy))};
    frame_w = cam_w;
    frame_h = cam_h;
  }
  msg::SkytrackTrackSelection s;
  s.target_system = config_.identity.payload_system;
  s.target_component = config_.identity.camera_component;
  s.request_id = id;
  s.frame_id = frame_id;
  s.x = static_cast<std::uint16_t>(std::max(0, box.x));
  s.y = static_cast<std::uint16_t>(std::max(0, box.y));
  s.width = static_cast<std::uint16_t>(std::max(0, box.w));
  s.height = static_cast<std::uint16_t>(std::max(0, box.h));
  s.frame_width = static_cast<std::uint16_t>(frame_w);
  s.frame_height = static_cast<std::uint16_t>(frame_h);
  PendingSelection pending{s, clock_.now(), 1, std::nullopt};
  for (auto it = recent_frames_.rbegin(); it != recent_frames_.rend(); ++it) {
    if (it->header.frame_id == frame_id && it->header.width == shown_w && it->header.height == shown_h) {
      pending.source = SelectionSource{it->jpeg, shown_w, shown_h, shown_box};
      break;
    }
  }
  selections_[id] = std::move(pending);
  send(s, UplinkClass::selection);
  event("selection " + std::to_string(id) + " sent: frame " + std::to_string(frame_id) + " box " +
        std::to_string(box.x) + "," + std::to_string(box.y) + " " + std::to_string(box.w) + "x" + std::to_string(box.h));
  return id;
}

std::optional<SelectionOutcome> GroundStation::selection_outcome(std::uint16_t request_id) const {
  if (auto it = selection_results_.find(request_id); it != selection_results_.end()) return it->second;
  return std::nullopt;
}

void GroundStation::resend_selections(MonoTime now) {
  for (auto it = selections_.begin(); it != selections_.end();) {
    auto& s = it->second;
    // The slow line's round trip counts (the budget's ack timeout): a selection resent while its answer is
    // on the way is applied twice, and the tracker restarts on the second.
    const auto wait = budget_.ack_timeout(std::chrono::milliseconds{config_.commands.ack_timeout_ms});
    if (now - s.last_sent >= wait) {
      if (s.attempts * wait >= kSelectionGiveUp) {
        event("selection " + std::to_string(it->first) + ": no answer, given up");
        selection_results_[it->first] = SelectionOutcome{};
        it = selections_.erase(it);
        continue;
      }
      s.last_sent = now;
      ++s.attempts;
      send(s.message, UplinkClass::selection);
    }
    ++it;
  }
}

void GroundStation::on_selection_result(const msg::SkytrackSelectionResult& m) {
  uplink_heard();
  const auto it = selections_.find(m.request_id);
  if (it == selections_.end()) return;  // a repeat, or not ours
  const PendingSelection pending = std::move(it->second);
  selections_.erase(it);
  SelectionOutcome o;
  o.answered = true;
  o.result = m.result;
  const std::string name = "selection " + std::to_string(m.request_id) + " (frame " + std::to_string(m.frame_id) + ")";
  if (m.result == kUnknownFrame) {
    if (!pending.source) {
      o.detail = "this station did not receive that frame: no patch to upload";
    } else if (auto started = start_fallback(m.request_id, pending.message, *pending.source); !started) {
      o.detail = started.error();
    } else {
      event(name + ": UNKNOWN_FRAME, the payload no longer has it; uploading the patch from the ground's copy");
      return;  // the outcome follows the upload (fallback_progress)
    }
  }
  selection_results_[m.request_id] = o;
  event(name + ": " + o.describe());
}

expected<void, std::string> GroundStation::start_fallback(std::uint16_t request_id, const msg::SkytrackTrackSelection& sent,
                                                          const SelectionSource& source) {
  auto patch = cut_patch(source);
  if (!patch) return unexpected("no patch: " + patch.error());
  // Where it was, in camera pixels (what the selection said): the payload scales the patch to that box.
  const transfer::Placement at{sent.frame_id, sent.x, sent.y, sent.width, sent.height};
  const auto flags = static_cast<std::uint8_t>(protocol::SkytrackTemplateFlags::START_TRACKING);
  if (auto r = upload_template(std::move(*patch), flags, at); !r) return unexpected(r.error());
  fallback_ = Fallback{request_id, upload_->transfer_id()};
  return {};
}

void GroundStation::fallback_progress() {
  if (!fallback_ || !upload_ || upload_->transfer_id() != fallback_->transfer_id) return;
  const auto state = upload_->state();
  if (state == transfer::UploadState::InProgress) return;
  SelectionOutcome o{true, kUnknownFrame, true, state == transfer::UploadState::Complete, {}};
  if (!o.upload_complete) o.detail = "upload " + view_.upload.state + (view_.upload.detail.empty() ? "" : ": " + view_.upload.detail);
  selection_results_[fallback_->request_id] = o;
  event("selection " + std::to_string(fallback_->request_id) + ": " + o.describe());
  fallback_.reset();
}

}  // namespace skytrack::gcs
