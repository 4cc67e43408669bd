#include "skytrack/eval/trackers.hpp"

#include "presets.hpp"

namespace skytrack::eval {

std::string_view to_string(TrackerError error) {
  switch (error) {
    case TrackerError::UnknownName: return "unknown tracker";
    case TrackerError::InitFailed: return "tracker init failed";
    case TrackerError::UpdateFailed: return "tracker update failed";
  }
  return "?";
}

std::vector<TrackerSpec> known_trackers() {
  auto all = detail::skytrack_presets();
  for (auto& spec : detail::opencv_trackers()) all.push_back(std::move(spec));
  return all;
}

std::string overridable_fields() { return detail::overridable_keys(); }

std::string known_tracker_names() {
  std::string names;
  for (const auto& spec : known_trackers()) names += (names.empty() ? "" : ", ") + spec.name;
  return names;
}

expected<std::unique_ptr<EvalTracker>, TrackerFailure> make_tracker(std::string_view name) {
  if (name.find(':') != std::string_view::npos) {
    auto spec = detail::skytrack_with_overrides(name);
    if (!spec) return skytrack::unexpected(TrackerFailure{TrackerError::UnknownName, spec.error()});
    return spec->make();
  }
  for (const auto& spec : known_trackers()) {
    if (spec.name == name) return spec.make();
  }
  return skytrack::unexpected(TrackerFailure{
      TrackerError::UnknownName, "'" + std::string{name} + "' (known: " + known_tracker_names() + ")"});
}

}  // namespace skytrack::eval
