// `skytrack-gcs run` against the scripted payload peer over UDP loopback: every example mission,
// a payload that never answers, one that only sends heartbeats, one that starts late, lost commands,
// signing, and a bad mission refused before anything is sent.
#include <fstream>

#include "gcs_harness.hpp"

namespace skytrack::gcs::test {
namespace {
using namespace std::chrono_literals;

skytrack::test::RunResult run_mission(const PeerHarness& h, const std::filesystem::path& mission,
                                      std::vector<std::string> extra = {}) {
  auto argv = h.gcs_args();
  argv.insert(argv.end(), extra.begin(), extra.end());
  argv.push_back("run");
  argv.push_back(mission.string());
  return skytrack::test::run(argv, 150s);
}

std::filesystem::path write_mission(const PeerHarness& h, const std::string& name, const std::string& text) {
  const auto p = h.dir() / name;
  std::ofstream{p} << text;
  return p;
}

class ExampleMission : public ::testing::TestWithParam<std::string> {};

TEST_P(ExampleMission, SucceedsAgainstTheScriptedPayload) {
  PeerHarness h;
  const auto mission = skytrack::test::source_dir() / "config" / "missions" / (GetParam() + ".yaml");
  const auto r = run_mission(h, mission);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("mission ok"), std::string::npos) << r.out;
  EXPECT_NE(h.peer_log().find("HEARTBEAT from 255/190"), std::string::npos);
  EXPECT_GT(std::filesystem::file_size(h.dir() / "session" / "session.tlog"), 0u);
  EXPECT_NE(slurp(h.dir() / "session" / "events.log").find("mission step 1 ok"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Gcs, ExampleMission,
                         ::testing::Values("demo", "select_centre", "standard_tracking", "sweep", "tune"));

TEST(MissionRun, DemoUploadsTheStoredTemplate) {
  PeerHarness h;
  const auto r = run_mission(h, skytrack::test::source_dir() / "config" / "missions" / "demo.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(h.peer_log().find("TEMPLATE 36x22 bytes=792"), std::string::npos) << h.peer_log();
  EXPECT_NE(r.out.find("target within 40 px of centre in 100.0 %"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::is_empty(h.dir() / "session" / "frames"));
}

TEST(MissionRun, PayloadThatNeverAnswersFailsWithinTheTimeout) {
  PeerHarness h{{"--mode", "silent"}};
  const auto m = write_mission(h, "m.yaml", "steps:\n  - wait_for_payload: {timeout_s: 3}\n  - hold: {duration_s: 1}\n");
  const auto start = std::chrono::steady_clock::now();
  const auto r = run_mission(h, m);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("[1/2] line 2 wait_for_payload: FAILED"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no HEARTBEAT"), std::string::npos) << r.out;
  EXPECT_LT(took, 20.0) << "the step must give up at its own timeout";
}

TEST(MissionRun, HeartbeatsWithoutAnswersSayTheUplinkIsSilent) {
  PeerHarness h{{"--mode", "deaf"}};
  const auto m = write_mission(h, "m.yaml", "steps:\n  - wait_for_payload: {timeout_s: 4}\n");
  const auto r = run_mission(h, m);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("never answered REQUEST_MESSAGE"), std::string::npos) << r.out;
}

TEST(MissionRun, LatePayloadIsStillDiscovered) {
  PeerHarness h{{"--start-delay-ms", "3000"}};
  const auto m = write_mission(h, "m.yaml", "steps:\n  - wait_for_payload: {timeout_s: 20}\n");
  const auto r = run_mission(h, m);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
}

TEST(MissionRun, LostCommandsAreRetriedWithTheConfirmationCounter) {
  PeerHarness h{{"--drop-commands", "3"}};
  const auto m = write_mission(h, "m.yaml",
                               "steps:\n  - wait_for_payload: {timeout_s: 20}\n"
                               "  - start_tracking: {point: [0.5, 0.5], timeout_s: 10}\n"
                               "  - wait_for_state: {state: TRACKING, timeout_s: 10}\n");
  const auto r = run_mission(h, m);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto log = h.peer_log();
  EXPECT_NE(log.find("COMMAND 2004 confirmation=0"), std::string::npos) << log;
  EXPECT_NE(log.find("COMMAND 512 confirmation=0"), std::string::npos) << log;
}

TEST(MissionRun, CommandRefusedNamesTheResult) {
  PeerHarness h{{"--drop-commands", "1000"}};
  const auto m = write_mission(h, "m.yaml",
                               "steps:\n  - stop_tracking: {timeout_s: 3}\n");
  const auto r = run_mission(h, m);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("CAMERA_STOP_TRACKING: no COMMAND_ACK"), std::string::npos) << r.out;
  const auto log = h.peer_log();
  EXPECT_NE(log.find("COMMAND 2010 confirmation=1"), std::string::npos) << log;
  EXPECT_NE(log.find("COMMAND 2010 confirmation=2"), std::string::npos) << log;
}

TEST(MissionRun, BadMissionIsRefusedBeforeAnythingIsSent) {
  PeerHarness h;
  const auto m = write_mission(h, "bad.yaml", "steps:\n  - wait_for_payload: {timeout_s: 3}\n  - fly: {}\n");
  const auto r = run_mission(h, m);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.yaml:3: steps[1]: unknown step 'fly'"), std::string::npos) << r.err;
  std::this_thread::sleep_for(1500ms);
  EXPECT_EQ(h.peer_log().find("HEARTBEAT from"), std::string::npos) << "something was sent";
}

TEST(MissionRun, SignedUplinkIsAcceptedAndUnsignedRefused) {
  PeerHarness keyholder;
  const auto key = keyholder.dir() / "k.key";
  auto kg = skytrack::test::run({skytrack::test::program("skytrack-gcs").string(), "keygen", "--out", key.string()}, 30s);
  ASSERT_EQ(kg.exit_code, 0) << kg.err;
  EXPECT_EQ(std::filesystem::status(key).permissions() & std::filesystem::perms::all,
            std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  const std::string mission = "steps:\n  - wait_for_payload: {timeout_s: 6}\n";
  {
    PeerHarness h{{"--key", key.string()}};
    const auto r = run_mission(h, write_mission(h, "m.yaml", mission), {"--key", key.string()});
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_NE(h.peer_log().find("HEARTBEAT from 255/190 signed"), std::string::npos) << h.peer_log();
    EXPECT_EQ(h.peer_log().find("REJECTED"), std::string::npos);
  }
  {
    PeerHarness h{{"--key", key.string()}};
    const auto r = run_mission(h, write_mission(h, "m.yaml", mission), {"--key", key.string(), "--no-sign"});
    EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
    EXPECT_NE(h.peer_log().find("REJECTED unsigned"), std::string::npos) << h.peer_log();
  }
}

TEST(MissionRun, ReplayTurnsTheSessionIntoTelemetryAndFrames) {
  PeerHarness h;
  const auto m = write_mission(h, "m.yaml",
                               "steps:\n  - wait_for_payload: {timeout_s: 20}\n"
                               "  - select: {centre_box: true, w: 40, h: 30}\n"
                               "  - wait_for_state: {state: TRACKING, timeout_s: 10}\n  - hold: {duration_s: 2}\n");
  ASSERT_EQ(run_mission(h, m).exit_code, 0);
  const auto out = h.dir() / "replayed";
  auto r = skytrack::test::run({skytrack::test::program("skytrack-gcs").string(), "replay",
                                (h.dir() / "session" / "session.tlog").string(), "--csv", (h.dir() / "t.csv").string(),
                                "--frames", out.string()},
                               60s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto csv = slurp(h.dir() / "t.csv");
  EXPECT_EQ(csv.rfind("time_unix_us,frame_id,state", 0), 0u);
  EXPECT_NE(csv.find(",TRACKING,"), std::string::npos);
  EXPECT_FALSE(std::filesystem::is_empty(out));
}

TEST(Cli, UnknownOptionIsRefusedByName) {
  auto r = skytrack::test::run({skytrack::test::program("skytrack-gcs").string(), "run", "--bogus", "x.yaml"}, 30s);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE((r.out + r.err).find("--bogus"), std::string::npos) << r.out << r.err;
  auto help = skytrack::test::run({skytrack::test::program("skytrack-gcs").string(), "--help"}, 30s);
  EXPECT_EQ(help.exit_code, 0);
  for (const char* word : {"console", "run", "keygen", "replay", "--uplink", "--downlink"}) {
    EXPECT_NE(help.out.find(word), std::string::npos) << word;
  }
}

}  // namespace
}  // namespace skytrack::gcs::test
