#include <gtest/gtest.h>

#include <fstream>

#include "skytrack/gcs/mission/mission.hpp"
#include "skytrack/test/paths.hpp"

namespace skytrack::gcs {
namespace {

expected<Mission, config::ConfigErrors> parse(const std::string& text, const std::filesystem::path& base = ".") {
  return parse_mission(text, "m.yaml", base);
}

// An error must be on `line` and mention `words` ("m.yaml:LINE: ...words..."); every error names the file.
void expect_error(const std::string& text, int line, const std::string& words) {
  auto r = parse(text);
  ASSERT_FALSE(r.has_value()) << "accepted:\n" << text;
  const std::string all = config::to_string(r.error());
  bool found = false;
  for (const auto& e : r.error()) {
    EXPECT_EQ(e.file, "m.yaml") << all;
    const std::string one = e.to_string();
    found = found || (e.line == line && one.rfind("m.yaml:" + std::to_string(line) + ": ", 0) == 0 &&
                      one.find(words) != std::string::npos);
  }
  EXPECT_TRUE(found) << "no error on line " << line << " with '" << words << "' in:\n" << all;
}

TEST(MissionParse, AcceptsEveryStepKind) {
  skytrack::test::TempDir dir;
  std::ofstream{dir / "t.png"} << "x";
  auto r = parse(R"(name: all
steps:
  - wait_for_payload: {timeout_s: 5}
  - upload_template: {path: t.png}
  - select: {x: 10, y: 20, w: 30, h: 40}
  - select: {centre_box: true, w: 32, h: 32}
  - start_tracking: {rectangle: [0.1, 0.1, 0.3, 0.4]}
  - start_tracking
  - stop_tracking
  - point_gimbal: {pitch_deg: -30, yaw_deg: 10}
  - point_gimbal: {yaw_rate: 0.5, duration_s: 2}
  - set_param: {name: TRK_THRESH, value: 0.85}
  - wait_for_state: {state: tracking, timeout_s: 3}
  - hold: {duration_s: 1.5}
  - assert_telemetry: {max_error_px: 20, min_percent: 75}
)", dir.path());
  ASSERT_TRUE(r.has_value()) << config::to_string(r.error());
  ASSERT_EQ(r->steps.size(), 13u);
  EXPECT_EQ(r->name, "all");
  EXPECT_EQ(r->steps[0].line, 3);
  EXPECT_EQ(std::get<UploadTemplate>(r->steps[1].action).path, dir.path() / "t.png");
  auto sel = std::get<Select>(r->steps[2].action);
  EXPECT_EQ(sel.x, 10);
  EXPECT_EQ(sel.h, 40);
  EXPECT_TRUE(std::get<Select>(r->steps[3].action).centre_box);
  auto def = std::get<StartTracking>(r->steps[5].action);
  ASSERT_TRUE(def.point.has_value());
  EXPECT_DOUBLE_EQ((*def.point)[0], 0.5);
  EXPECT_EQ(std::get<WaitForState>(r->steps[10].action).state, "TRACKING");
  EXPECT_DOUBLE_EQ(std::get<AssertTelemetry>(r->steps[12].action).min_percent, 75.0);
}

TEST(MissionParse, UnknownStepNamesItsLine) {
  expect_error("steps:\n  - hold: {duration_s: 1}\n  - jump: {height_m: 3}\n", 3, "unknown step 'jump'");
}

TEST(MissionParse, WrongTypeNamesTheValueLine) {
  expect_error("steps:\n  - hold:\n      duration_s: ten\n", 3, "steps[0].hold.duration_s: expected a number, got 'ten'");
}

TEST(MissionParse, MissingFileNamesItsLine) {
  expect_error("steps:\n  - wait_for_payload\n  - upload_template:\n      path: /nonexistent/x.png\n", 4,
               "no such file");
}

TEST(MissionParse, MissingFieldNamesTheStepLine) {
  expect_error("steps:\n  - set_param: {value: 3}\n", 2, "steps[0].set_param.name: missing");
}

TEST(MissionParse, UnknownFieldIsRefused) {
  expect_error("steps:\n  - hold: {duration_s: 1,\n           duraton: 3}\n", 3,
               "steps[0].hold.duraton: unknown key (known here: duration_s)");
}

TEST(MissionParse, OutOfRangeIsRefused) {
  expect_error("steps:\n  - assert_telemetry: {max_error_px: 10, min_percent: 150}\n", 2,
               "steps[0].assert_telemetry.min_percent: 150 not in [0, 100]");
}

TEST(MissionParse, UnknownStateIsRefused) {
  expect_error("steps:\n\n  - wait_for_state: {state: FLYING}\n", 3, "unknown state 'FLYING'");
}

TEST(MissionParse, ConflictingGimbalTargetsAreRefused) {
  expect_error("steps:\n  - point_gimbal: {pitch_deg: 3, yaw_rate: 0.2, duration_s: 1}\n", 2, "angles");
  expect_error("steps:\n  - point_gimbal: {yaw_rate: 0.2}\n", 2, "duration_s");
}

TEST(MissionParse, BadSelectIsRefused) {
  expect_error("steps:\n  - select: {x: 1, y: 2, w: 2, h: 10}\n", 2, "select.w");
  expect_error("steps:\n  - select: {x: 1, w: 20, h: 10}\n", 2, "steps[0].select.y: missing");
}

TEST(MissionParse, SyntaxErrorNamesItsLine) {
  auto r = parse("steps:\n  - hold: {duration_s: 1\n  - hold: [\n");
  ASSERT_FALSE(r.has_value());
  EXPECT_GT(r.error().front().line, 1) << config::to_string(r.error());
}

TEST(MissionParse, StructureErrors) {
  expect_error("stepz:\n  - hold: {duration_s: 1}\n", 1, "stepz: unknown key (known here: name, steps)");
  expect_error("steps: []\n", 1, "non-empty");
  expect_error("steps:\n  - {hold: {duration_s: 1}, stop_tracking: {}}\n", 2, "one key");
}

TEST(MissionParse, UnreadableFileIsAnError) {
  auto r = load_mission("/nonexistent/mission.yaml");
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(config::to_string(r.error()), "/nonexistent/mission.yaml: no such file\n");
}

TEST(MissionParse, ExampleMissionsInTheRepositoryAreValid) {
  const auto dir = skytrack::test::source_dir() / "config" / "missions";
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    auto r = load_mission(entry.path());
    EXPECT_TRUE(r.has_value()) << config::to_string(r.error());
    ++count;
  }
  EXPECT_GE(count, 3);
}

}  // namespace
}  // namespace skytrack::gcs
