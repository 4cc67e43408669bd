#include "skytrack/payload/stored_template.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <skytrack/shared/image_header.hpp>
#include <skytrack/transfer/template_upload.hpp>

namespace skytrack::payload {

expected<cv::Mat, std::string> load_stored_template(const std::filesystem::path& path) {
  if (auto size = check_image_file(path, transfer::template_image_limit()); !size) {
    return unexpected("mode.template: " + size.error());
  }
  cv::Mat image = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  if (image.empty()) return unexpected("mode.template: " + path.string() + ": not a readable image");
  if (image.channels() == 4) cv::cvtColor(image, image, cv::COLOR_BGRA2BGR);
  return image;
}

}  // namespace skytrack::payload
