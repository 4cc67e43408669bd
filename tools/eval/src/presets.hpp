#pragma once
// Private: the skytrack::tracking presets (skytrack_presets.cpp) and OpenCV's trackers
// (opencv_trackers.cpp) that known_trackers() lists.
#include <string>
#include <string_view>
#include <vector>

#include "skytrack/eval/trackers.hpp"

namespace skytrack::eval::detail {
[[nodiscard]] std::vector<TrackerSpec> skytrack_presets();
[[nodiscard]] std::vector<TrackerSpec> opencv_trackers();
// "PRESET:key=value:key=value": one of skytrack_presets() with some Params fields set (the keys are the
// field names, overridable_keys() lists them); the error names what is wrong.
[[nodiscard]] expected<TrackerSpec, std::string> skytrack_with_overrides(std::string_view name);
[[nodiscard]] std::string overridable_keys();
}  // namespace skytrack::eval::detail
