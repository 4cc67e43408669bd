#pragma once
// Camera URI syntax: SCHEME ':' BODY [ '?' KEY '=' VALUE { '&' KEY '=' VALUE } ]
// The query is split at the LAST '?', so crop:images:/d?width=320 gives crop the options.
#include <map>
#include <skytrack/camera/camera.hpp>
#include <string>
#include <string_view>

namespace skytrack::camera {

struct CameraUri {
  CameraKind kind = CameraKind::sim;
  std::string body;                          // path, device, config file, or (crop) the inner URI
  std::map<std::string, std::string> query;  // raw options, checked by apply_query()
};

[[nodiscard]] expected<CameraUri, CameraError> parse_camera_uri(std::string_view uri);

// Applies the query onto options; unknown keys and bad values are refused by name. Keys that do
// not apply to the URI's kind (e.g. width= on file:) are refused too.
[[nodiscard]] expected<CameraOptions, CameraError> apply_query(const CameraUri& parsed, std::string_view uri,
                                                               CameraOptions options);

}  // namespace skytrack::camera
