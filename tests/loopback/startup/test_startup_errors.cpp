// The real programs started with bad paths: a directory where a key belongs, a file that cannot be read,
// a signing state that cannot be written, a config that is a directory. Each must stop with a message
// naming the path and a non-zero exit, never an abort (an ifstream of a directory throws from underflow:
// that was SIGABRT, exit 134).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>

#include "skytrack/test/paths.hpp"
#include "skytrack/test/ports.hpp"
#include "skytrack/test/process.hpp"

namespace skytrack::test {
namespace {

using namespace std::chrono_literals;

// A 0600 key file (the format `skytrack-gcs keygen` writes).
std::filesystem::path write_key(const TempDir& dir) {
  const auto key = dir / "k.key";
  std::ofstream{key} << std::string(64, 'a') << "\n";
  ::chmod(key.c_str(), 0600);
  return key;
}

// A directory of mode 0700, so a permission check does not refuse it before it is read.
std::filesystem::path key_directory(const TempDir& dir) {
  const auto d = dir / "key-dir";
  std::filesystem::create_directory(d);
  ::chmod(d.c_str(), 0700);
  return d;
}

// Exits with `code` and says `words` on stderr; says which in the failure message.
void expect_refusal(const RunResult& r, int code, const std::string& words) {
  EXPECT_FALSE(r.timed_out);
  EXPECT_EQ(r.exit_code, code) << r.err;
  EXPECT_NE(r.err.find(words), std::string::npos) << "expected '" << words << "' in:\n" << r.err;
}

std::vector<std::string> payload(std::vector<std::string> args) {
  args.insert(args.begin(), {program("skytrack-payload").string(), "--duration", "1", "--uplink",
                             "udpin:127.0.0.1:" + std::to_string(free_udp_port()), "--downlink",
                             "udp:127.0.0.1:" + std::to_string(free_udp_port())});
  return args;
}

TEST(StartupErrors, PayloadNamesAKeyPathThatIsADirectory) {
  TempDir dir;
  const auto key = key_directory(dir);
  expect_refusal(run(payload({"--key", key.string()}), 30s), 2,
                 "signing.key_file " + key.string() + ": key file path is not a regular file");
}

TEST(StartupErrors, PayloadNamesAKeyFileThatCannotBeRead) {
  // A regular 0600 file whose read fails (EIO), for root too.
  expect_refusal(run(payload({"--key", "/proc/self/mem"}), 30s), 2,
                 "signing.key_file /proc/self/mem: key file cannot be read");
}

TEST(StartupErrors, PayloadRefusesASigningStateItCannotWrite) {
  TempDir dir;
  const auto key = write_key(dir);
  const auto state = dir / "no-such-folder" / "payload.state";
  expect_refusal(run(payload({"--key", key.string(), "--signing-state", state.string()}), 30s), 2,
                 "signing.state_file " + state.string() + ": signing state file cannot be written (its folder " +
                     (dir / "no-such-folder").string() + ": No such file or directory)");
  const auto as_dir = key_directory(dir);
  expect_refusal(run(payload({"--key", key.string(), "--signing-state", as_dir.string()}), 30s), 2,
                 "signing.state_file " + as_dir.string() + ": signing state path is not a regular file");
}

std::vector<std::string> gcs(const TempDir& dir, std::vector<std::string> args) {
  std::ofstream{dir / "m.yaml"} << "steps:\n  - wait_for_payload: {timeout_s: 1}\n";
  std::vector<std::string> argv{program("skytrack-gcs").string(), "--downlink", "udpin:127.0.0.1:0", "--uplink",
                                "udp:127.0.0.1:" + std::to_string(free_udp_port()), "--session",
                                (dir / "session").string()};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.insert(argv.end(), {"run", (dir / "m.yaml").string()});
  return argv;
}

TEST(StartupErrors, GroundStationNamesAKeyPathThatIsADirectory) {
  TempDir dir;
  const auto key = key_directory(dir);
  expect_refusal(run(gcs(dir, {"--key", key.string()}), 30s), 2,
                 "signing key " + key.string() + ": key file path is not a regular file");
  expect_refusal(run(gcs(dir, {"--key", "/proc/self/mem"}), 30s), 2, "signing key /proc/self/mem: key file cannot be read");
}

TEST(StartupErrors, GroundStationNamesAConfigThatIsADirectoryAndAStateItCannotWrite) {
  TempDir dir;
  expect_refusal(run(gcs(dir, {"-c", dir.path().string()}), 30s), 2, dir.path().string() + ": is a directory, not a file");
  const auto key = write_key(dir);
  std::ofstream{dir / "gcs.yaml"} << "signing: {key_file: k.key, state_file: no-such-folder/gcs.state}\n";
  expect_refusal(run(gcs(dir, {"-c", (dir / "gcs.yaml").string()}), 30s), 2,
                 "signing state " + (dir / "no-such-folder" / "gcs.state").string() +
                     ": signing state file cannot be written");
}

TEST(StartupErrors, MavToolNamesAKeyPathThatIsADirectory) {
  TempDir dir;
  const auto key = key_directory(dir);
  expect_refusal(run({program("skytrack-mav").string(), "encode", "--key", key.string()}, 30s, "{}\n"), 1,
                 key.string() + ": key file path is not a regular file");
}

TEST(StartupErrors, SimSnapshotAndLinkNameAConfigThatIsADirectory) {
  TempDir dir;
  expect_refusal(run({program("skytrack-sim-snapshot").string(), "--config", dir.path().string(), "--out",
                      (dir / "t.png").string()},
                     30s),
                 2, dir.path().string() + ": is a directory, not a file");
  const auto r = run({program("skytrack-link").string(), "--config", dir.path().string()}, 30s);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(dir.path().string()), std::string::npos) << r.err;
}

}  // namespace
}  // namespace skytrack::test
