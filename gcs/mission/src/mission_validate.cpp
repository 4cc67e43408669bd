// Each mission step's validate(): every field out of range, named relative to the step (the parser
// prefixes "steps[N].kind"); a problem of the step as a whole has an empty field.
#include <algorithm>
#include <cmath>

#include "skytrack/gcs/mission/mission.hpp"

namespace skytrack::gcs {
namespace {

constexpr double kMaxTimeS = 24 * 3600.0;

void in_range(FieldErrors& out, const std::string& field, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi)) out.push_back({field, format_number(v) + " not in [" + format_number(lo) + ", " + format_number(hi) + "]"});
}

void timeout(FieldErrors& out, double v) { in_range(out, "timeout_s", v, 0.1, kMaxTimeS); }

template <std::size_t N>
void in_range(FieldErrors& out, const std::string& field, const std::optional<std::array<double, N>>& v, double lo,
              double hi) {
  if (!v) return;
  for (std::size_t i = 0; i < N; ++i) in_range(out, field + "[" + std::to_string(i) + "]", (*v)[i], lo, hi);
}

void in_range(FieldErrors& out, const std::string& field, const std::optional<double>& v, double lo, double hi) {
  if (v) in_range(out, field, *v, lo, hi);
}

}  // namespace

FieldErrors WaitForPayload::validate() const {
  FieldErrors out;
  timeout(out, timeout_s);
  return out;
}

FieldErrors UploadTemplate::validate() const {
  FieldErrors out;
  if (path.empty()) out.push_back({"path", "must name a template image"});
  timeout(out, timeout_s);
  return out;
}

FieldErrors Select::validate() const {
  FieldErrors out;
  in_range(out, "w", w, 4, 4096);
  in_range(out, "h", h, 4, 4096);
  if (!centre_box) {
    in_range(out, "x", x, 0, 16384);
    in_range(out, "y", y, 0, 16384);
  }
  in_range(out, "timeout_s", timeout_s, 0.1, kMaxTimeS);
  return out;
}

FieldErrors StartTracking::validate() const {
  FieldErrors out;
  in_range(out, "point", point, 0.0, 1.0);
  in_range(out, "radius", radius, 0.0, 1.0);
  in_range(out, "rectangle", rectangle, 0.0, 1.0);
  timeout(out, timeout_s);
  if (point && rectangle) out.push_back({"", "give point or rectangle, not both"});
  if (rectangle && ((*rectangle)[2] <= (*rectangle)[0] || (*rectangle)[3] <= (*rectangle)[1])) {
    out.push_back({"rectangle", "bottom-right must be right of and below top-left"});
  }
  return out;
}

FieldErrors StopTracking::validate() const {
  FieldErrors out;
  timeout(out, timeout_s);
  return out;
}

FieldErrors PointGimbal::validate() const {
  FieldErrors out;
  in_range(out, "pitch_deg", pitch_deg, -180, 180);
  in_range(out, "yaw_deg", yaw_deg, -360, 360);
  in_range(out, "pitch_rate", pitch_rate, -1, 1);
  in_range(out, "yaw_rate", yaw_rate, -1, 1);
  in_range(out, "duration_s", duration_s, 0.0, kMaxTimeS);
  timeout(out, timeout_s);
  const bool angles = pitch_deg || yaw_deg;
  const bool rates = pitch_rate || yaw_rate;
  if (angles == rates) out.push_back({"", "give angles (pitch_deg/yaw_deg) or rates (pitch_rate/yaw_rate)"});
  if (rates && !(duration_s > 0)) out.push_back({"", "rates need duration_s > 0"});
  return out;
}

FieldErrors SetParam::validate() const {
  FieldErrors out;
  if (name.empty() || name.size() > 16) out.push_back({"name", "'" + name + "' must be 1..16 characters"});
  in_range(out, "value", value, -1e30, 1e30);
  timeout(out, timeout_s);
  return out;
}

FieldErrors WaitForState::validate() const {
  FieldErrors out;
  const auto states = known_tracker_states();
  if (std::find(states.begin(), states.end(), state) == states.end()) {
    std::string known;
    for (const auto s : states) known += (known.empty() ? "" : ", ") + std::string{s};
    out.push_back({"state", "unknown state '" + state + "' (known: " + known + ")"});
  }
  timeout(out, timeout_s);
  return out;
}

FieldErrors Hold::validate() const {
  FieldErrors out;
  in_range(out, "duration_s", duration_s, 0.0, kMaxTimeS);
  return out;
}

FieldErrors AssertTelemetry::validate() const {
  FieldErrors out;
  in_range(out, "max_error_px", max_error_px, 0.0, 1e5);
  in_range(out, "min_percent", min_percent, 0.0, 100.0);
  in_range(out, "min_samples", min_samples, 1, 1000000);
  return out;
}

}  // namespace skytrack::gcs
