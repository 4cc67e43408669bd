#pragma once
// The paper's way, as the ground station's fallback: when the payload answers a selection with
// UNKNOWN_FRAME (the frame has left its ring), the ground cuts the patch from its own copy of that frame
// (the sampled JPEG it showed the operator) and uploads it as a template that says where it was cut
// (transfer::Placement: the frame id and the box in camera pixels), so the payload scales it back to the
// camera's resolution and starts its search around that place, not over the whole frame.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "skytrack/gcs/session/overlay.hpp"
#include "skytrack/shared/expected.hpp"
#include "skytrack/transfer/template_upload.hpp"

namespace skytrack::gcs {

// The ground's copy of what a selection was drawn on, kept with the selection until it is answered.
struct SelectionSource {
  std::vector<std::uint8_t> jpeg;  // the sampled frame as received
  int shown_w = 0, shown_h = 0;    // its size (SKYTRACK_FRAME_CHUNK width/height)
  PixelRect shown_box;             // the operator's box on it
};

// The grey patch under the box (clipped to the image), row-major. Errors name the problem: a JPEG that
// does not decode or is not the size its header said, a box outside it.
[[nodiscard]] expected<transfer::TemplateImage, std::string> cut_patch(const SelectionSource& source);

}  // namespace skytrack::gcs
