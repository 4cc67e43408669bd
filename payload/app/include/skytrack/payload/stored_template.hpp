#pragma once
// The stored template of autonomous mode (mode.template), read at start-up. Its size is checked from the
// file's header before anything is decoded (a 16000 x 16000 PNG is 509 MB once decoded): no larger than
// an uploaded template may be (transfer::template_image_limit()).
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

#include <skytrack/shared/expected.hpp>

namespace skytrack::payload {

// BGR or grey; errors start with "mode.template: PATH: " and say what was wrong (missing, not an image,
// over the limit, which they name).
[[nodiscard]] expected<cv::Mat, std::string> load_stored_template(const std::filesystem::path& path);

}  // namespace skytrack::payload
