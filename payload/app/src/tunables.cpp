#include <skytrack/payload/tunables.hpp>

#include <array>
#include <cmath>
#include <memory>

#include <skytrack/gimbal/params.hpp>

namespace skytrack::payload {
using protocol::MavParamType;
namespace {

using P = tracking::Params;
const std::array<TrackerTunable, 12> kTrackerTunables{{
    {"TRK_THRESH", "match_threshold", &P::match_threshold, -1.0, 1.0, "ZNCC threshold of a match (paper 0.9)"},
    {"TRK_REL_RATIO", "relative_ratio", &P::relative_ratio, 0.0, 1.0, "relative acceptance ratio"},
    {"TRK_ROT_COPIES", "rotation_copies", &P::rotation_copies, 1, 360, "rotated template copies (paper 36)"},
    {"TRK_ROT_SPAN", "track_rotation_span_deg", &P::track_rotation_span_deg, 0, 180, "angles searched while tracking"},
    {"TRK_ROT_STEP", "track_rotation_step_deg", &P::track_rotation_step_deg, 0.5, 90, "angle step while tracking"},
    {"TRK_KF_SIGMA", "kalman_sigma", &P::kalman_sigma, 1e-4, 1000, "Kalman process noise sigma (paper 0.4)"},
    {"TRK_MEAS_VAR", "measurement_var_px2", &P::measurement_var_px2, 1e-4, 1e6, "Kalman R (px^2, paper 1)"},
    {"TRK_WIN_SIGMAS", "window_sigmas", &P::window_sigmas, 0.1, 50, "search window half-size in sigmas"},
    {"TRK_LOST_MISSES", "lost_after_misses", &P::lost_after_misses, 1, 1000000, "misses before LOST"},
    {"TRK_PYR_LEVELS", "pyramid_levels", &P::pyramid_levels, 0, 8, "re-detection pyramid levels"},
    {"TRK_MODEL_AREA", "model_area_px", &P::model_area_px, 0, 1e6, "template resampled to this area (0 off)"},
    {"TRK_TPL_UPDATE", "template_update_rate", &P::template_update_rate, 0, 1, "template blend per frame"},
}};

}  // namespace

std::span<const TrackerTunable> tracker_tunables() { return kTrackerTunables; }

const TrackerTunable* find_tracker_tunable_by_param(std::string_view param) {
  for (const auto& t : kTrackerTunables) {
    if (t.param == param) return &t;
  }
  return nullptr;
}

const TrackerTunable* find_tracker_tunable_by_key(std::string_view key) {
  for (const auto& t : kTrackerTunables) {
    if (t.key == key) return &t;
  }
  return nullptr;
}

double get(const tracking::Params& p, const TrackerTunable& t) {
  return std::visit([&p](auto m) { return static_cast<double>(p.*m); }, t.member);
}

void set(tracking::Params& p, const TrackerTunable& t, double value) {
  std::visit(
      [&p, value](auto m) {
        using V = std::remove_reference_t<decltype(p.*m)>;
        p.*m = static_cast<V>(value);
      },
      t.member);
}

std::optional<std::string> add_tunables(ParamTable& table, const gimbal::ControlParams& control,
                                        const tracking::Params& tracker,
                                        std::function<void(const std::string&, double)> on_control,
                                        std::function<void(const tracking::Params&)> on_tracker) {
  for (const auto& spec : gimbal::control_param_table()) {
    const double current = control.*spec.member;
    const auto err = table.add(ParamSpec{std::string{spec.name}, MavParamType::REAL32, spec.min, spec.max, current,
                                         std::string{spec.description}},
                               [on_control](const std::string& name, double v) {
                                 if (on_control) on_control(name, v);
                                 return true;
                               });
    if (err) return std::string{spec.name} + ": " + std::string{to_string(*err)};
  }
  // The tracker's values live on here (main thread) so every change is validated as a whole.
  auto shared = std::make_shared<tracking::Params>(tracker);
  for (const auto& t : kTrackerTunables) {
    const bool integer = std::holds_alternative<int tracking::Params::*>(t.member);
    const auto err = table.add(
        ParamSpec{std::string{t.param}, integer ? MavParamType::INT32 : MavParamType::REAL32, t.min, t.max,
                  get(tracker, t), std::string{t.description}},
        [shared, &t, on_tracker](const std::string&, double v) {
          tracking::Params next = *shared;
          set(next, t, v);
          if (!next.validate().empty()) return false;
          *shared = next;
          if (on_tracker) on_tracker(next);
          return true;
        });
    if (err) return std::string{t.param} + ": " + std::string{to_string(*err)};
  }
  return std::nullopt;
}

}  // namespace skytrack::payload
