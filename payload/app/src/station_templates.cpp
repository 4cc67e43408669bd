// Template upload (SKYTRACK_TEMPLATE_BEGIN / _CHUNK, transfer::TemplateReceiver): a completed patch is
// checked (size, variance) before COMPLETE is sent, stored when asked, and handed to the frame loop.
#include <skytrack/payload/station.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace skytrack::payload {

namespace msg = protocol::msg;

void PayloadStation::on_template_begin(const msg::SkytrackTemplateBegin& m, const ReplyTo& from) {
  if (!addressed_to_us(m.target_system, m.target_component, settings_.identity, Addressee::camera)) return;
  template_from_ = from;
  if (auto a = templates_.on_begin(m, from.system, from.component, clock_.now())) {
    send(from.link, Component::camera, *a);
  }
  finish_template(from);
}

void PayloadStation::on_template_chunk(const msg::SkytrackTemplateChunk& m, const ReplyTo& from) {
  if (!addressed_to_us(m.target_system, m.target_component, settings_.identity, Addressee::camera)) return;
  template_from_ = from;
  if (auto a = templates_.on_chunk(m, clock_.now())) send(from.link, Component::camera, *a);
  finish_template(from);
}

void PayloadStation::finish_template(const ReplyTo& from) {
  auto img = templates_.take_completed();
  if (!img) return;
  using TS = protocol::SkytrackTransferStatus;
  const int type = img->format == protocol::SkytrackPixelFormat::BGR8 ? CV_8UC3 : CV_8UC1;
  cv::Mat patch = cv::Mat(img->height, img->width, type, img->bytes.data()).clone();
  const auto snap = frames_.snapshot();
  const cv::Size frame_size = snap.have_frame ? cv::Size{snap.width, snap.height} : cv::Size{640, 480};
  std::optional<SelectionError> bad;
  const auto& b = templates_.completed_begin();
  std::optional<TemplatePlacement> placement;  // a selection's patch, cut on the ground: search where it was
  if (b.box_width > 0 && b.box_height > 0) {
    placement = TemplatePlacement{b.frame_id, {b.box_x, b.box_y, b.box_width, b.box_height}};
    if (b.box_width > frame_size.width || b.box_height > frame_size.height) {
      bad = SelectionError::too_large;  // before the resize spends memory on it
    } else if (patch.size() != placement->box.size()) {
      // Cut from the ground's sampled-down copy: back to the camera's scale, which the tracker matches at.
      cv::resize(patch.clone(), patch, placement->box.size(), 0, 0, cv::INTER_LINEAR);
    }
  }
  if (!bad) bad = check_template(patch, frame_size, settings_.selection);
  TS status = TS::COMPLETE;
  if (bad) {
    status = *bad == SelectionError::zero_variance ? TS::REJECTED_ZERO_VARIANCE : TS::REJECTED_SIZE;
    status_text(make_event(EventKind::template_rejected, to_string(*bad)));
  }
  const std::uint8_t flags = templates_.completed_flags();
  send(from.link, Component::camera, templates_.finish(status));
  if (bad) return;
  if ((flags & static_cast<std::uint8_t>(protocol::SkytrackTemplateFlags::STORE)) != 0 &&
      !settings_.template_store_path.empty()) {
    if (!cv::imwrite(settings_.template_store_path, patch)) {
      log_->warn("could not store the uploaded template in {}", settings_.template_store_path);
    }
  }
  const bool start = (flags & static_cast<std::uint8_t>(protocol::SkytrackTemplateFlags::START_TRACKING)) != 0;
  frames_.push(TemplateRequest{patch, TemplateSource::upload, start, placement});
}

}  // namespace skytrack::payload
