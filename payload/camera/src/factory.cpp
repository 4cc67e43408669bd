#include <skytrack/camera/uri.hpp>

#include "cameras.hpp"

namespace skytrack::camera {

expected<std::unique_ptr<Camera>, CameraError> open_camera(std::string_view uri_text,
                                                           const CameraOptions& given, const Clock& clock,
                                                           PointingSource pointing) {
  auto parsed = parse_camera_uri(uri_text);
  if (!parsed) return unexpected(parsed.error());
  auto options = apply_query(*parsed, uri_text, given);
  if (!options) return unexpected(options.error());
  const std::string uri{uri_text};
  switch (parsed->kind) {
    case CameraKind::v4l2:
      return detail::make_v4l2_camera(uri, parsed->body, *options, clock);
    case CameraKind::sim:
      return detail::make_sim_camera(uri, parsed->body, *options, clock, std::move(pointing));
    case CameraKind::file:
    case CameraKind::images: {
      auto source = parsed->kind == CameraKind::file
                        ? detail::open_video(parsed->body, uri, options->timeout_ms, options->loop)
                        : detail::open_folder(parsed->body, uri, options->loop);
      if (!source) return unexpected(source.error());
      return detail::make_source_camera(parsed->kind, uri, std::move(*source), *options, clock);
    }
    case CameraKind::crop: {
      auto inner = parse_camera_uri(parsed->body);  // checked by parse_camera_uri already
      if (!inner) return unexpected(inner.error());
      auto source = inner->kind == CameraKind::file
                        ? detail::open_video(inner->body, uri, options->timeout_ms, options->loop)
                        : detail::open_folder(inner->body, uri, options->loop);
      if (!source) return unexpected(source.error());
      return detail::make_crop_camera(uri, std::move(*source), *options, clock, std::move(pointing));
    }
  }
  return unexpected(CameraError{CameraErrc::unknown_scheme, uri, "unhandled kind"});
}

}  // namespace skytrack::camera
