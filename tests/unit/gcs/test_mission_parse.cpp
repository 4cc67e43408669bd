#include <gtest/gtest.h>

#include <fstream>

#include "skytrack/gcs/mission/mission.hpp"
#include "skytrack/test/paths.hpp"

namespace skytrack::gcs {
namespace {

expected<Mission, MissionError> parse(const std::string& text, const std::filesystem::path& base = ".") {
  return parse_mission(text, "m.yaml", base);
}

// The error must be on `line` and mention `words`.
void expect_error(const std::string& text, int line, const std::string& words) {
  auto r = parse(text);
  ASSERT_FALSE(r.has_value()) << "accepted:\n" << text;
  EXPECT_EQ(r.error().line, line) << r.error().to_string();
  EXPECT_NE(r.error().message.find(words), std::string::npos) << r.error().to_string();
  EXPECT_EQ(r.error().to_string().rfind("m.yaml:" + std::to_string(line) + ": ", 0), 0u)
      << r.error().to_string();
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
  ASSERT_TRUE(r.has_value()) << r.error().to_string();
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
  expect_error("steps:\n  - hold:\n      duration_s: ten\n", 3, "hold.duration_s: expected a number");
}

TEST(MissionParse, MissingFileNamesItsLine) {
  expect_error("steps:\n  - wait_for_payload\n  - upload_template:\n      path: /nonexistent/x.png\n", 4,
               "no such file");
}

TEST(MissionParse, MissingFieldNamesTheStepLine) {
  expect_error("steps:\n  - set_param: {value: 3}\n", 2, "missing field 'name'");
}

TEST(MissionParse, UnknownFieldIsRefused) {
  expect_error("steps:\n  - hold: {duration_s: 1,\n           duraton: 3}\n", 3, "unknown field 'duraton'");
}

TEST(MissionParse, OutOfRangeIsRefused) {
  expect_error("steps:\n  - assert_telemetry: {max_error_px: 10, min_percent: 150}\n", 2, "not in [0, 100]");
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
  expect_error("steps:\n  - select: {x: 1, w: 20, h: 10}\n", 2, "missing field 'y'");
}

TEST(MissionParse, SyntaxErrorNamesItsLine) {
  auto r = parse("steps:\n  - hold: {duration_s: 1\n  - hold: [\n");
  ASSERT_FALSE(r.has_value());
  EXPECT_GT(r.error().line, 1) << r.error().to_string();
}

TEST(MissionParse, StructureErrors) {
  expect_error("stepz:\n  - hold: {duration_s: 1}\n", 1, "unknown top-level key 'stepz'");
  expect_error("steps: []\n", 1, "non-empty");
  expect_error("steps:\n  - {hold: {duration_s: 1}, stop_tracking: {}}\n", 2, "one key");
}

TEST(MissionParse, UnreadableFileIsAnError) {
  auto r = load_mission("/nonexistent/mission.yaml");
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().to_string().find("cannot read"), std::string::npos);
}

TEST(MissionParse, ExampleMissionsInTheRepositoryAreValid) {
  const auto dir = skytrack::test::source_dir() / "config" / "missions";
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    auto r = load_mission(entry.path());
    EXPECT_TRUE(r.has_value()) << r.error().to_string();
    ++count;
  }
  EXPECT_GE(count, 3);
}

}  // namespace
}  // namespace skytrack::gcs
