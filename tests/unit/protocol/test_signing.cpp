#include <gtest/gtest.h>

#include <skytrack/protocol/frame.hpp>
#include <skytrack/protocol/messages.hpp>
#include <skytrack/protocol/signing.hpp>
#include <skytrack/test/paths.hpp>

#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <vector>

#include "test_support.hpp"

namespace skytrack::protocol {
namespace {

using namespace std::chrono_literals;
using testing::bytes_of;
using testing::gimbal_heartbeat;
using testing::hex;

// FakeClock starts one hour after its wall_start: this puts wall_now() at 2025-01-01T00:00Z, the time of the
// reference's signed test vector (timestamp 31561920000000).
WallTime vector_wall_start() { return WallTime{std::chrono::seconds{1735689600}} - 1h; }

Frame decoded(const EncodedFrame& f) {
  auto d = decode_frame(f.span());
  EXPECT_TRUE(d.has_value());
  return *d;
}

TEST(SigningTimestamp, CountsTenMicrosecondsSince2015) {
  EXPECT_EQ(signing_timestamp(WallTime{std::chrono::seconds{1735689600}}), 31561920000000ULL);
  EXPECT_EQ(signing_timestamp(WallTime{std::chrono::seconds{1420070400}} + 10us), 1U);
  EXPECT_EQ(signing_timestamp(WallTime{std::chrono::seconds{1000}}), 0U);
}

// reference/mavlink-and-gcs.md 1.3: the signed heartbeat test vector.
TEST(Signer, HeartbeatTestVectorByteForByte) {
  FakeClock clock{vector_wall_start()};
  auto signer = Signer::create(SigningKey::from_passphrase("test"), 1, clock);
  ASSERT_TRUE(signer.has_value());
  const auto f = encode(gimbal_heartbeat(), FrameHeader{1, 154, 0}, &*signer);
  EXPECT_EQ(bytes_of(f), hex("fd 09 01 00 00 01 9a 00 00 00 00 00 00 00 1a 08 00 04 03 fd 37 | "
                             "01 00 b0 07 95 b4 1c | 82 53 81 d0 71 c5"));
}

TEST(Signer, TimestampsStrictlyIncreaseWithinOneClockTick) {
  FakeClock clock;
  auto signer = Signer::create(SigningKey::from_passphrase("k"), 0, clock);
  ASSERT_TRUE(signer.has_value());
  std::uint64_t last = 0;
  for (int i = 0; i < 100; ++i) {
    const auto f = decoded(encode(gimbal_heartbeat(), FrameHeader{1, 1, 0}, &*signer));
    ASSERT_GT(f.signature->timestamp, last);
    last = f.signature->timestamp;
  }
  clock.advance(1s);
  const auto f = decoded(encode(gimbal_heartbeat(), FrameHeader{1, 1, 0}, &*signer));
  EXPECT_EQ(f.signature->timestamp, signing_timestamp(clock.wall_now()));
}

TEST(Signer, StateSurvivesRestartEvenWhenTheClockGoesBack) {
  test::TempDir dir;
  const auto state = dir / "signing.state";
  std::uint64_t last = 0;
  {
    FakeClock clock;
    auto signer = Signer::create(SigningKey::from_passphrase("k"), 2, clock, state);
    ASSERT_TRUE(signer.has_value());
    for (int i = 0; i < 5; ++i) (void)signer->sign(std::vector<std::uint8_t>(12, 0));
    last = signer->last_timestamp();
  }  // saved on destruction
  ASSERT_TRUE(std::filesystem::exists(state));
  EXPECT_EQ(std::filesystem::status(state).permissions() & std::filesystem::perms::others_all,
            std::filesystem::perms::none);
  FakeClock earlier{FakeClock{}.wall_now() - 24h};
  auto signer = Signer::create(SigningKey::from_passphrase("k"), 2, earlier, state);
  ASSERT_TRUE(signer.has_value());
  (void)signer->sign(std::vector<std::uint8_t>(12, 0));
  EXPECT_EQ(signer->last_timestamp(), last + 1);
}

TEST(Signer, SavesAtLeastOnceAMinuteWhileSigning) {
  test::TempDir dir;
  const auto state = dir / "signing.state";
  FakeClock clock;
  auto signer = Signer::create(SigningKey::from_passphrase("k"), 0, clock, state);
  ASSERT_TRUE(signer.has_value());
  const auto stored = [&state] {
    std::ifstream in{state};
    std::uint64_t v = 1;
    in >> v;
    return v;
  };
  EXPECT_EQ(stored(), 0U);  // written on creation: a state that cannot be kept is refused at start-up
  (void)signer->sign(std::vector<std::uint8_t>(12, 0));
  EXPECT_EQ(stored(), 0U);  // not on every frame
  clock.advance(61s);
  (void)signer->sign(std::vector<std::uint8_t>(12, 0));
  EXPECT_EQ(stored(), signer->last_timestamp());
}

TEST(Signer, AStateThatCannotBeKeptIsRefusedOnCreation) {
  test::TempDir dir;
  FakeClock clock;
  const auto key = SigningKey::from_passphrase("k");
  const auto missing_folder = dir / "no-such-folder" / "signing.state";
  auto signer = Signer::create(key, 0, clock, missing_folder);
  ASSERT_FALSE(signer.has_value());
  EXPECT_EQ(signer.error(), SignerError::state_write_failed);
  EXPECT_EQ(describe(signer.error(), missing_folder),
            missing_folder.string() + ": signing state file cannot be written (its folder " +
                (dir / "no-such-folder").string() + ": No such file or directory)");
  signer = Signer::create(key, 0, clock, dir.path());  // a directory: never read as a file
  ASSERT_FALSE(signer.has_value());
  EXPECT_EQ(signer.error(), SignerError::state_not_a_file);
}

TEST(Signer, CorruptStateIsAClearError) {
  test::TempDir dir;
  const auto state = dir / "signing.state";
  std::ofstream{state} << "yesterday\n";
  FakeClock clock;
  const auto signer = Signer::create(SigningKey::from_passphrase("k"), 0, clock, state);
  ASSERT_FALSE(signer.has_value());
  EXPECT_EQ(signer.error(), SignerError::state_corrupt);
}

class VerifierTest : public ::testing::Test {
 protected:
  FakeClock clock_;
  SigningKey key_ = SigningKey::from_passphrase("uplink");
  Signer signer_ = std::move(*Signer::create(key_, 1, clock_));
  Verifier verifier_{key_, SigningPolicy::require_signed, clock_};

  EncodedFrame signed_heartbeat(std::uint8_t sysid = 255) {
    return encode(gimbal_heartbeat(), FrameHeader{sysid, 190, 0}, &signer_);
  }
};

TEST_F(VerifierTest, AcceptsCorrectlySignedFrames) {
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(verifier_.check(decoded(signed_heartbeat())).has_value());
  EXPECT_EQ(verifier_.stats().accepted_signed, 10U);
  EXPECT_EQ(verifier_.stats().rejected(), 0U);
}

TEST_F(VerifierTest, RejectsUnsignedWhenRequired) {
  const auto f = decoded(encode(gimbal_heartbeat(), FrameHeader{255, 190, 0}));
  const auto r = verifier_.check(f);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error(), Rejection::unsigned_frame);
  EXPECT_EQ(verifier_.stats().unsigned_frame, 1U);
  verifier_.set_policy(SigningPolicy::accept_unsigned);
  EXPECT_TRUE(verifier_.check(f).has_value());
  EXPECT_EQ(verifier_.stats().accepted_unsigned, 1U);
}

TEST_F(VerifierTest, AcceptUnsignedStillVerifiesSignedFrames) {
  Verifier lax{key_, SigningPolicy::accept_unsigned, clock_};
  auto other = Signer::create(SigningKey::from_passphrase("not the key"), 1, clock_);
  const auto f = decoded(encode(gimbal_heartbeat(), FrameHeader{255, 190, 0}, &*other));
  EXPECT_EQ(lax.check(f).error(), Rejection::bad_signature);
}

TEST_F(VerifierTest, RejectsBadSignature) {
  auto bytes = signed_heartbeat();
  bytes.bytes[bytes.size - 1] ^= 0x01;
  const auto r = verifier_.check(decoded(bytes));
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error(), Rejection::bad_signature);
  EXPECT_EQ(verifier_.stats().bad_signature, 1U);
}

TEST_F(VerifierTest, RejectsTamperedTimestamp) {
  auto bytes = signed_heartbeat();
  bytes.bytes[bytes.size - 12] ^= 0x01;  // low byte of the timestamp
  EXPECT_EQ(verifier_.check(decoded(bytes)).error(), Rejection::bad_signature);
}

TEST_F(VerifierTest, RejectsReplay) {
  const auto f = decoded(signed_heartbeat());
  ASSERT_TRUE(verifier_.check(f).has_value());
  const auto r = verifier_.check(f);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error(), Rejection::replay);
  EXPECT_EQ(verifier_.stats().replay, 1U);
}

TEST_F(VerifierTest, RejectsOlderFrameOfTheSameStream) {
  const auto older = decoded(signed_heartbeat());
  const auto newer = decoded(signed_heartbeat());
  ASSERT_TRUE(verifier_.check(newer).has_value());
  EXPECT_EQ(verifier_.check(older).error(), Rejection::replay);
}

TEST_F(VerifierTest, StreamsAreSeparatePerSystemComponentAndLink) {
  const auto a = decoded(signed_heartbeat(10));
  const auto b = decoded(signed_heartbeat(11));
  ASSERT_TRUE(verifier_.check(b).has_value());
  EXPECT_TRUE(verifier_.check(a).has_value()) << "older timestamp, but another sysid";
  EXPECT_EQ(verifier_.stream_count(), 2U);
}

TEST_F(VerifierTest, RejectsNewStreamMoreThanAMinuteOld) {
  const auto stale = decoded(signed_heartbeat(20));  // stamped now
  clock_.advance(61s);
  const auto r = verifier_.check(stale);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error(), Rejection::too_old);
  EXPECT_EQ(verifier_.stats().too_old, 1U);
  const auto recent = decoded(signed_heartbeat(21));
  clock_.advance(59s);
  EXPECT_TRUE(verifier_.check(recent).has_value());
}

TEST_F(VerifierTest, RejectsTooManyStreams) {
  Verifier small{key_, SigningPolicy::require_signed, clock_, 2};
  ASSERT_TRUE(small.check(decoded(signed_heartbeat(1))).has_value());
  ASSERT_TRUE(small.check(decoded(signed_heartbeat(2))).has_value());
  const auto r = small.check(decoded(signed_heartbeat(3)));
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error(), Rejection::too_many_streams);
  EXPECT_EQ(small.stats().too_many_streams, 1U);
}

TEST_F(VerifierTest, AdoptsLaterTimestampsIntoTheLinkSigner) {
  FakeClock ahead{FakeClock{}.wall_now() + 10min};
  auto remote = Signer::create(key_, 3, ahead);
  const auto f = decoded(encode(gimbal_heartbeat(), FrameHeader{1, 100, 0}, &*remote));
  auto local = Signer::create(key_, 1, clock_);
  verifier_.adopt_into(&*local);
  ASSERT_TRUE(verifier_.check(f).has_value());
  EXPECT_EQ(local->last_timestamp(), f.signature->timestamp);
  EXPECT_EQ(verifier_.local_timestamp(), f.signature->timestamp);
  // A badly signed frame from further ahead moves nothing.
  FakeClock further{FakeClock{}.wall_now() + 20min};
  auto forger = Signer::create(SigningKey::from_passphrase("forger"), 3, further);
  const auto forged = decoded(encode(gimbal_heartbeat(), FrameHeader{1, 100, 1}, &*forger));
  EXPECT_FALSE(verifier_.check(forged).has_value());
  EXPECT_EQ(local->last_timestamp(), f.signature->timestamp);
}

TEST_F(VerifierTest, ReplayStateSurvivesARestart) {
  test::TempDir dir;
  const auto state = dir / "uplink.streams";
  const auto captured = decoded(signed_heartbeat(255));   // "captured off the air", then accepted
  const auto later = decoded(signed_heartbeat(255));
  const auto other = decoded(signed_heartbeat(42));
  ASSERT_TRUE(verifier_.check(captured).has_value());
  ASSERT_TRUE(verifier_.check(later).has_value());
  ASSERT_TRUE(verifier_.check(other).has_value());
  ASSERT_TRUE(verifier_.save_state(state).has_value());
  struct stat st {};
  ASSERT_EQ(::stat(state.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600U);

  // A fresh verifier (the restarted process) would take the captured frame as a new stream...
  Verifier forgetful{key_, SigningPolicy::require_signed, clock_};
  EXPECT_TRUE(forgetful.check(captured).has_value());
  // ...one that loads the state refuses it and the last frame, and takes the next one.
  Verifier restarted{key_, SigningPolicy::require_signed, clock_};
  ASSERT_TRUE(restarted.load_state(state).has_value());
  EXPECT_EQ(restarted.stream_count(), 2U);
  EXPECT_EQ(restarted.local_timestamp(), std::max(verifier_.local_timestamp(), later.signature->timestamp));
  EXPECT_EQ(restarted.check(captured).error(), Rejection::replay);
  EXPECT_EQ(restarted.check(later).error(), Rejection::replay);
  EXPECT_EQ(restarted.check(other).error(), Rejection::replay);
  EXPECT_TRUE(restarted.check(decoded(signed_heartbeat(255))).has_value());
  Verifier first_start{key_, SigningPolicy::require_signed, clock_};
  EXPECT_TRUE(first_start.load_state(dir / "absent").has_value());
  EXPECT_EQ(first_start.stream_count(), 0U);
}

TEST_F(VerifierTest, CorruptReplayStateIsAClearError) {
  test::TempDir dir;
  for (const char* text : {"255 190 1\n", "255 190 1 12x\n", "300 190 1 5\n", "yesterday\n"}) {
    std::ofstream{dir / "bad.streams"} << text;
    Verifier v{key_, SigningPolicy::require_signed, clock_};
    const auto r = v.load_state(dir / "bad.streams");
    ASSERT_FALSE(r.has_value()) << text;
    EXPECT_EQ(r.error(), SignerError::state_corrupt) << text;
  }
}

TEST(SigningKey, SaveLoadRoundTripWithMode0600) {
  test::TempDir dir;
  const auto path = dir / "uplink.key";
  const auto key = SigningKey::from_passphrase("round trip");
  ASSERT_TRUE(key.save(path).has_value());
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600U);
  const auto back = SigningKey::load(path);
  ASSERT_TRUE(back.has_value()) << to_string(back.error());
  EXPECT_EQ(*back, key);
}

TEST(SigningKey, LoadErrorsSayWhatIsWrong) {
  test::TempDir dir;
  EXPECT_EQ(SigningKey::load(dir / "missing.key").error(), KeyError::not_found);

  const auto open = dir / "open.key";
  ASSERT_TRUE(SigningKey::from_passphrase("x").save(open).has_value());
  std::filesystem::permissions(open, std::filesystem::perms::others_read, std::filesystem::perm_options::add);
  EXPECT_EQ(SigningKey::load(open).error(), KeyError::insecure_permissions);

  const auto shortkey = dir / "short.key";
  ASSERT_TRUE(SigningKey::from_passphrase("x").save(shortkey).has_value());
  std::ofstream{shortkey} << "abcdef\n";
  EXPECT_EQ(SigningKey::load(shortkey).error(), KeyError::bad_format);

  const auto nothex = dir / "nothex.key";
  ASSERT_TRUE(SigningKey::from_passphrase("x").save(nothex).has_value());
  std::ofstream{nothex} << std::string(63, 'a') << "g\n";
  EXPECT_EQ(SigningKey::load(nothex).error(), KeyError::bad_format);

  EXPECT_EQ(SigningKey::from_passphrase("x").save(dir / "no/such/dir/k").error(), KeyError::write_failed);

  const auto folder = dir / "key-folder";  // mode 0700: no permission check stops it before it is read
  std::filesystem::create_directory(folder);
  std::filesystem::permissions(folder, std::filesystem::perms::owner_all);
  EXPECT_EQ(SigningKey::load(folder).error(), KeyError::not_a_file);
  EXPECT_EQ(SigningKey::load("/proc/self/mem").error(), KeyError::unreadable);  // a 0600 file whose read fails
}

TEST(SigningKey, LoadsThirtyTwoRawBytes) {
  test::TempDir dir;
  const auto path = dir / "raw.key";
  const auto key = SigningKey::from_passphrase("raw");
  ASSERT_TRUE(SigningKey{}.save(path).has_value());  // creates the file with mode 0600
  {
    std::ofstream out{path, std::ios::binary | std::ios::trunc};
    out.write(reinterpret_cast<const char*>(key.bytes().data()), 32);
  }
  const auto back = SigningKey::load(path);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(*back, key);
}

}  // namespace
}  // namespace skytrack::protocol
