// Issue 2's loopback acceptance: a template upload through skytrack-link at 57600 bit/s completes
// byte-identical despite loss, duplication and reordering, and resumes after an outage. Issue 11 item 3:
// with both sides chattering on the other priorities (frames overtake chunks in the queues), a strict
// verifier refuses no frame as a replay — frames are signed as they leave, not when queued.
#include <gtest/gtest.h>

#include <iostream>

#include "upload_harness.hpp"
#include "skytrack/test/paths.hpp"

using namespace std::chrono_literals;
using skytrack::test::textured_patch;
using skytrack::test::UploadOutcome;
using skytrack::test::UploadRun;
using skytrack::transfer::UploadState;

namespace {
void report(const char* what, const UploadRun& run, const UploadOutcome& r) {
  const double ideal = skytrack::test::ideal_upload_seconds(run.image, run.rate_bps);
  std::cout << what << ": seed=" << run.seed << " " << to_string(r.state) << " in " << r.seconds << " s (ideal "
            << ideal << " s, ratio " << r.seconds / ideal << "), chunks sent " << r.progress.chunks_sent << "/"
            << r.progress.chunks_total << ", begins " << r.progress.begins_sent << ", rejected frames "
            << r.frames_rejected << ", replay refusals " << r.replay_refusals << " (+ " << r.replayed_copies
            << " copies the link made)\n";
}

// The link's reordered units, both directions (from its counter lines).
std::uint64_t reordered(const std::string& link_output) {
  std::uint64_t total = 0;
  for (std::size_t at = link_output.find(" reordered="); at != std::string::npos;
       at = link_output.find(" reordered=", at + 1)) {
    total += std::stoull(link_output.substr(at + 11));
  }
  return total;
}

// `image` uploaded through skytrack-link with `link_flags` (its logs in a folder of their own), reported.
UploadOutcome upload(const char* what, skytrack::transfer::TemplateImage image, std::uint32_t seed,
                     std::vector<std::string> link_flags = {}) {
  skytrack::test::TempDir dir;
  UploadRun run;
  run.image = std::move(image);
  run.seed = seed;
  run.work_dir = dir.path();
  run.link_flags = std::move(link_flags);
  auto r = skytrack::test::run_upload(run);
  report(what, run, r);
  return r;
}

// What every upload here must end with: COMPLETE, and the payload holding the very bytes sent.
::testing::AssertionResult completed_intact(const UploadOutcome& r) {
  if (r.state != UploadState::Complete) return ::testing::AssertionFailure() << to_string(r.state) << "\n" << r.link_output;
  if (!r.byte_identical) return ::testing::AssertionFailure() << "complete, but the bytes differ";
  return ::testing::AssertionSuccess();
}
}  // namespace

TEST(UploadOverLink, TwentyPercentLossWithTrafficOnEveryPriorityHasNoReplayRefusals) {
  const auto r = upload("20% loss, chatter", textured_patch(64, 64, 4), 20260104,
                        {"--loss-pct", "20", "--latency-ms", "60", "--jitter-ms", "20"});
  ASSERT_TRUE(completed_intact(r));
  EXPECT_GT(r.progress.retransmissions, 0U);  // the loss really happened
  EXPECT_EQ(r.replay_refusals, 0U) << "frames reached a strict verifier with timestamps out of order";
  EXPECT_EQ(r.replayed_copies, 0U);           // this link duplicates nothing
}

TEST(UploadOverLink, CompletesThroughTwentyPercentLossDuplicationAndReordering) {
  const auto r = upload("20% loss", textured_patch(64, 64, 1), 20260101,
                        {"--loss-pct", "20", "--dup-pct", "5", "--reorder-pct", "5", "--latency-ms", "60", "--jitter-ms", "20"});
  ASSERT_TRUE(completed_intact(r));
  EXPECT_GT(r.progress.retransmissions, 0U);  // the loss really happened
  // Duplicated frames are byte-identical copies, refused as replays; besides them, only a frame the link
  // delivered after a later one may be refused (one per reordering), never one that left out of order.
  EXPECT_GT(r.replayed_copies, 0U);
  EXPECT_LE(r.replay_refusals, reordered(r.link_output)) << r.link_output;
}

TEST(UploadOverLink, ResumesAfterAnOutageInTheMiddle) {
  // 64x64 takes ~0.9 s at 57600 bit/s: the link goes down 0.4 s after it starts, for 6 s.
  const auto r = upload("outage", textured_patch(64, 64, 2), 20260102,
                        {"--loss-pct", "5", "--outage", "0.4:6.4", "--latency-ms", "60"});
  ASSERT_TRUE(completed_intact(r));
  EXPECT_GT(r.seconds, 6.0);
}

TEST(UploadOverLink, SmallPatchOnACleanLinkNeedsNoRetransmission) {
  const auto r = upload("clean", textured_patch(22, 36, 3), 20260103);
  ASSERT_TRUE(completed_intact(r));
  EXPECT_EQ(r.progress.retransmissions, 0U);
  EXPECT_EQ(r.progress.begins_sent, 1U);
  EXPECT_EQ(r.replay_refusals, 0U);
}
