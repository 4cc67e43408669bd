#pragma once
// Runs a validated Mission against a live Station, step by step, each with its own deadline.
// Every step ends in a StepResult; the first failure stops the mission (later steps would act on a
// payload in an unknown state). Progress lines go to `out` ("[3/8] line 9 wait_for_state: ok (2.1 s)").
#include <ostream>
#include <string>
#include <vector>

#include "skytrack/gcs/client/station.hpp"
#include "skytrack/gcs/mission/mission.hpp"

namespace skytrack::gcs {

struct StepResult {
  bool ok = false;
  std::string message;  // why it failed, or a short summary of what happened
  double elapsed_s = 0;
};

struct MissionReport {
  bool ok = false;
  std::vector<StepResult> steps;  // one per step run (fewer than the mission's when one failed)
};

// Loads an image file as a grey template (OpenCV reads PNG, PGM, JPEG, ...).
[[nodiscard]] expected<transfer::TemplateImage, std::string> load_template_image(const std::filesystem::path& path);

class MissionRunner {
 public:
  MissionRunner(Station& station, std::ostream& out) : station_{station}, out_{out} {}
  [[nodiscard]] MissionReport run(const Mission& mission);

 private:
  StepResult execute(const Step& step);
  StepResult run_step(const WaitForPayload& s);
  StepResult run_step(const UploadTemplate& s);
  StepResult run_step(const Select& s);
  StepResult run_step(const StartTracking& s);
  StepResult run_step(const StopTracking& s);
  StepResult run_step(const PointGimbal& s);
  StepResult run_step(const SetParam& s);
  StepResult run_step(const WaitForState& s);
  StepResult run_step(const Hold& s);
  StepResult run_step(const AssertTelemetry& s);
  StepResult wait_command(CommandId id, double timeout_s, const std::string& what);

  Station& station_;
  std::ostream& out_;
  std::optional<std::pair<MonoTime, MonoTime>> last_hold_;
};

}  // namespace skytrack::gcs
