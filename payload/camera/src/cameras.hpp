#pragma once
// The concrete cameras behind open_camera(); private to the library.
#include <memory>
#include <skytrack/camera/camera.hpp>

#include "sources.hpp"

namespace skytrack::camera::detail {

[[nodiscard]] std::unique_ptr<Camera> make_source_camera(CameraKind kind, std::string uri,
                                                         std::unique_ptr<IndexedSource> source,
                                                         const CameraOptions& options, const Clock& clock);

[[nodiscard]] std::unique_ptr<Camera> make_crop_camera(std::string uri, std::unique_ptr<IndexedSource> source,
                                                       const CameraOptions& options, const Clock& clock,
                                                       PointingSource pointing);

[[nodiscard]] expected<std::unique_ptr<Camera>, CameraError> make_sim_camera(std::string uri,
                                                                             const std::string& config_path,
                                                                             const CameraOptions& options,
                                                                             const Clock& clock,
                                                                             PointingSource pointing);

[[nodiscard]] expected<std::unique_ptr<Camera>, CameraError> make_v4l2_camera(std::string uri,
                                                                              const std::string& device,
                                                                              const CameraOptions& options,
                                                                              const Clock& clock);

}  // namespace skytrack::camera::detail
