#pragma once
// The tracker's tunables exposed as MAVLink parameters (TRK_*) and as keys of the config's
// `tracker:` section, plus the glue that puts them and the control law's (gimbal::control_param_table,
// GMB_*) into one ParamTable. Tracker values set at run time apply from the next template on (the
// tracker is rebuilt from its Params when a target is set); control-law values apply at once.
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <variant>

#include <skytrack/gimbal/control_law.hpp>
#include <skytrack/payload/param_table.hpp>
#include <skytrack/tracking/tracker.hpp>

namespace skytrack::payload {

struct TrackerTunable {
  std::string_view param;       // MAVLink name, ≤ 16 chars
  std::string_view key;         // tracker: section key (the Params field)
  std::variant<double tracking::Params::*, int tracking::Params::*> member;
  double min;
  double max;
  std::string_view description;
};

[[nodiscard]] std::span<const TrackerTunable> tracker_tunables();
[[nodiscard]] const TrackerTunable* find_tracker_tunable_by_param(std::string_view param);
[[nodiscard]] const TrackerTunable* find_tracker_tunable_by_key(std::string_view key);
[[nodiscard]] double get(const tracking::Params& p, const TrackerTunable& t);
void set(tracking::Params& p, const TrackerTunable& t, double value);

// Fills `table` with the GMB_* and TRK_* parameters at their current values. `on_control` /
// `on_tracker` are called (on the caller's thread) after a value passed its range check and, for the
// tracker, Params::validate() on a copy; they carry the change to the frame loop.
[[nodiscard]] std::optional<std::string> add_tunables(
    ParamTable& table, const gimbal::ControlParams& control, const tracking::Params& tracker,
    std::function<void(const std::string&, double)> on_control,
    std::function<void(const tracking::Params&)> on_tracker);

}  // namespace skytrack::payload
