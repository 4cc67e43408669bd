#pragma once
// Private: the skytrack::tracking presets (skytrack_presets.cpp) and OpenCV's trackers
// (opencv_trackers.cpp) that known_trackers() lists.
#include <vector>

#include "skytrack/eval/trackers.hpp"

namespace skytrack::eval::detail {
[[nodiscard]] std::vector<TrackerSpec> skytrack_presets();
[[nodiscard]] std::vector<TrackerSpec> opencv_trackers();
}  // namespace skytrack::eval::detail
