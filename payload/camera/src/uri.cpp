#include <charconv>
#include <set>
#include <skytrack/camera/uri.hpp>
#include <skytrack/sim/config.hpp>
#include <string>

namespace skytrack::camera {
namespace {

CameraError err(CameraErrc code, std::string_view uri, std::string detail) {
  return CameraError{code, std::string{uri}, std::move(detail)};
}

template <class T>
bool parse_number(const std::string& text, T& out) {
  const char* end = text.data() + text.size();
  auto [p, ec] = std::from_chars(text.data(), end, out);
  return ec == std::errc{} && p == end;
}

bool parse_bool(const std::string& text, bool& out) {
  if (text == "1" || text == "true" || text == "yes")
    out = true;
  else if (text == "0" || text == "false" || text == "no")
    out = false;
  else
    return false;
  return true;
}

// "v4l2:, file:, images:, sim:, crop:" with suffix ":"
std::string scheme_list(std::string_view suffix) {
  std::string text;
  for (const auto& n : kCameraKindNames) text += (text.empty() ? "" : ", ") + std::string{n.name} + std::string{suffix};
  return text;
}

}  // namespace

std::string_view to_string(CameraKind k) { return name_of(kCameraKindNames, k); }

std::string_view to_string(CameraErrc e) {
  switch (e) {
    case CameraErrc::bad_uri:
      return "bad URI";
    case CameraErrc::unknown_scheme:
      return "unknown scheme";
    case CameraErrc::missing_source:
      return "missing source";
    case CameraErrc::open_failed:
      return "open failed";
    case CameraErrc::no_frames:
      return "no frames";
    case CameraErrc::timeout:
      return "timeout";
    case CameraErrc::end_of_stream:
      return "end of stream";
    case CameraErrc::read_failed:
      return "read failed";
    case CameraErrc::sim_config:
      return "bad sim config";
  }
  return "?";
}

std::string CameraError::message() const {
  return "camera '" + uri + "': " + std::string{to_string(code)} + (detail.empty() ? "" : ": " + detail);
}

expected<CameraUri, CameraError> parse_camera_uri(std::string_view uri) {
  if (uri.empty()) return unexpected(err(CameraErrc::bad_uri, uri, "empty URI"));
  const auto colon = uri.find(':');
  if (colon == std::string_view::npos || colon == 0) {
    return unexpected(err(CameraErrc::bad_uri, uri, "expected SCHEME:..., one of " + scheme_list(":")));
  }
  const std::string_view scheme = uri.substr(0, colon);
  CameraUri out;
  if (const auto kind = value_of(kCameraKindNames, scheme)) {
    out.kind = *kind;
  } else {
    return unexpected(
        err(CameraErrc::unknown_scheme, uri, "'" + std::string{scheme} + "' is not one of " + scheme_list("")));
  }
  std::string_view rest = uri.substr(colon + 1);
  const auto q = rest.rfind('?');
  if (q != std::string_view::npos) {
    std::string_view query = rest.substr(q + 1);
    rest = rest.substr(0, q);
    while (!query.empty()) {
      const auto amp = query.find('&');
      const std::string_view item = query.substr(0, amp);
      query = amp == std::string_view::npos ? std::string_view{} : query.substr(amp + 1);
      if (item.empty()) continue;
      const auto eq = item.find('=');
      if (eq == std::string_view::npos || eq == 0) {
        return unexpected(
            err(CameraErrc::bad_uri, uri, "option '" + std::string{item} + "' is not KEY=VALUE"));
      }
      const std::string key{item.substr(0, eq)};
      if (out.query.contains(key))
        return unexpected(err(CameraErrc::bad_uri, uri, "option '" + key + "' given twice"));
      out.query[key] = std::string{item.substr(eq + 1)};
    }
  }
  out.body = std::string{rest};
  if (out.body.empty() && out.kind != CameraKind::sim) {
    return unexpected(err(CameraErrc::bad_uri, uri,
                          std::string{scheme} + ": needs a " +
                              (out.kind == CameraKind::v4l2     ? "device, e.g. v4l2:/dev/video0"
                               : out.kind == CameraKind::crop   ? "source URI, e.g. crop:images:DIR"
                               : out.kind == CameraKind::images ? "folder"
                                                                : "path")));
  }
  if (out.kind == CameraKind::crop) {
    auto inner = parse_camera_uri(out.body);
    if (!inner) return unexpected(err(inner.error().code, uri, "crop source: " + inner.error().detail));
    if (inner->kind != CameraKind::file && inner->kind != CameraKind::images) {
      return unexpected(
          err(CameraErrc::bad_uri, uri,
              "crop source must be file: or images:, not " + std::string{to_string(inner->kind)} + ":"));
    }
  }
  return out;
}

expected<CameraOptions, CameraError> apply_query(const CameraUri& parsed, std::string_view uri,
                                                 CameraOptions o) {
  std::set<std::string> allowed{"pace", "timeout_ms", "grey"};
  switch (parsed.kind) {
    case CameraKind::v4l2:
      allowed.insert("fps");
      break;
    case CameraKind::file:
    case CameraKind::images:
      allowed.insert({"fps", "loop"});
      break;
    case CameraKind::sim:
      allowed.insert({"fps", "seed"});
      break;
    case CameraKind::crop:
      allowed.insert({"fps", "loop", "width", "height", "source_hfov_deg"});
      break;
  }
  for (const auto& [key, value] : parsed.query) {
    if (!allowed.contains(key)) {
      return unexpected(
          err(CameraErrc::bad_uri, uri,
              "option '" + key + "' does not apply to " + std::string{to_string(parsed.kind)} + ":"));
    }
    const auto bad = [&](std::string_view what) {
      return unexpected(
          err(CameraErrc::bad_uri, uri, "option " + key + "='" + value + "': " + std::string{what}));
    };
    if (key == "pace") {
      if (value == "realtime")
        o.pacing = Pacing::realtime;
      else if (value == "fast")
        o.pacing = Pacing::fast;
      else
        return bad("must be realtime or fast");
    } else if (key == "timeout_ms") {
      if (!parse_number(value, o.timeout_ms) || o.timeout_ms < 1 || o.timeout_ms > 600000) {
        return bad("must be an integer in [1, 600000]");
      }
    } else if (key == "grey") {
      if (!parse_bool(value, o.grey)) return bad("must be 0 or 1");
    } else if (key == "loop") {
      if (!parse_bool(value, o.loop)) return bad("must be 0 or 1");
    } else if (key == "fps") {
      if (!parse_number(value, o.fps) || !(o.fps > 0 && o.fps <= 1000))
        return bad("must be a number in (0, 1000]");
    } else if (key == "width") {
      if (!parse_number(value, o.crop_width_px) || o.crop_width_px < 16 || o.crop_width_px > sim::kMaxSimCameraSidePx) {
        return bad("must be an integer in [16, " + std::to_string(sim::kMaxSimCameraSidePx) + "]");
      }
    } else if (key == "height") {
      if (!parse_number(value, o.crop_height_px) || o.crop_height_px < 16 || o.crop_height_px > sim::kMaxSimCameraSidePx) {
        return bad("must be an integer in [16, " + std::to_string(sim::kMaxSimCameraSidePx) + "]");
      }
    } else if (key == "source_hfov_deg") {
      if (!parse_number(value, o.crop_source_hfov_deg) ||
          !(o.crop_source_hfov_deg > 0.5 && o.crop_source_hfov_deg < 170)) {
        return bad("must be a number in (0.5, 170)");
      }
    } else if (key == "seed") {
      std::uint64_t seed = 0;
      if (!parse_number(value, seed)) return bad("must be a non-negative integer");
      o.sim_seed = seed;
    }
  }
  // The same bound as a sim camera's: every frame the ring keeps is this size.
  if (static_cast<long long>(o.crop_width_px) * o.crop_height_px > sim::kMaxSimCameraPixels) {
    return unexpected(err(CameraErrc::bad_uri, uri,
                          "width x height = " + std::to_string(static_cast<long long>(o.crop_width_px) * o.crop_height_px) +
                              " pixels, more than the limit of " + std::to_string(sim::kMaxSimCameraPixels)));
  }
  return o;
}

}  // namespace skytrack::camera
