// Issue 2's loopback acceptance: a template upload through skytrack-link at 57600 bit/s completes
// byte-identical despite loss, duplication and reordering, and resumes after an outage. Issue 11 item 3:
// with both sides chattering on the other priorities (frames overtake chunks in the queues), a strict
// verifier refuses no frame as a replay — frames are signed as they leave, not when queued.
#include <gtest/gtest.h>

#include <iostream>

#include "upload_harness.hpp"
#include "skytrack/test/paths.hpp"

using namespace std::chrono_literals;
using skytrack::test::UploadRun;
using skytrack::transfer::UploadState;

namespace {
void report(const char* what, const UploadRun& run, const skytrack::test::UploadOutcome& r) {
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
}  // namespace

TEST(UploadOverLink, TwentyPercentLossWithTrafficOnEveryPriorityHasNoReplayRefusals) {
  skytrack::test::TempDir dir;
  UploadRun run;
  run.image = skytrack::test::textured_patch(64, 64, 4);
  run.seed = 20260104;
  run.work_dir = dir.path();
  run.link_flags = {"--loss-pct", "20", "--latency-ms", "60", "--jitter-ms", "20"};
  const auto r = skytrack::test::run_upload(run);
  report("20% loss, chatter", run, r);
  ASSERT_EQ(r.state, UploadState::Complete) << r.link_output;
  EXPECT_TRUE(r.byte_identical);
  EXPECT_GT(r.progress.retransmissions, 0U);  // the loss really happened
  EXPECT_EQ(r.replay_refusals, 0U) << "frames reached a strict verifier with timestamps out of order";
  EXPECT_EQ(r.replayed_copies, 0U);           // this link duplicates nothing
}

TEST(UploadOverLink, CompletesThroughTwentyPercentLossDuplicationAndReordering) {
  skytrack::test::TempDir dir;
  UploadRun run;
  run.image = skytrack::test::textured_patch(64, 64, 1);
  run.seed = 20260101;
  run.work_dir = dir.path();
  run.link_flags = {"--loss-pct", "20", "--dup-pct", "5", "--reorder-pct", "5", "--latency-ms", "60",
                    "--jitter-ms", "20"};
  const auto r = skytrack::test::run_upload(run);
  report("20% loss", run, r);
  ASSERT_EQ(r.state, UploadState::Complete) << r.link_output;
  EXPECT_TRUE(r.byte_identical);
  EXPECT_GT(r.progress.retransmissions, 0U);  // the loss really happened
  // Duplicated frames are byte-identical copies, refused as replays; besides them, only a frame the link
  // delivered after a later one may be refused (one per reordering), never one that left out of order.
  EXPECT_GT(r.replayed_copies, 0U);
  EXPECT_LE(r.replay_refusals, reordered(r.link_output)) << r.link_output;
}

TEST(UploadOverLink, ResumesAfterAnOutageInTheMiddle) {
  skytrack::test::TempDir dir;
  UploadRun run;
  run.image = skytrack::test::textured_patch(64, 64, 2);
  run.seed = 20260102;
  run.work_dir = dir.path();
  // 64x64 takes ~0.9 s at 57600 bit/s: the link goes down 0.4 s after it starts, for 6 s.
  run.link_flags = {"--loss-pct", "5", "--outage", "0.4:6.4", "--latency-ms", "60"};
  const auto r = skytrack::test::run_upload(run);
  report("outage", run, r);
  ASSERT_EQ(r.state, UploadState::Complete) << r.link_output;
  EXPECT_TRUE(r.byte_identical);
  EXPECT_GT(r.seconds, 6.0);
}

TEST(UploadOverLink, SmallPatchOnACleanLinkNeedsNoRetransmission) {
  skytrack::test::TempDir dir;
  UploadRun run;
  run.image = skytrack::test::textured_patch(22, 36, 3);
  run.seed = 20260103;
  run.work_dir = dir.path();
  const auto r = skytrack::test::run_upload(run);
  report("clean", run, r);
  ASSERT_EQ(r.state, UploadState::Complete) << r.link_output;
  EXPECT_TRUE(r.byte_identical);
  EXPECT_EQ(r.progress.retransmissions, 0U);
  EXPECT_EQ(r.progress.begins_sent, 1U);
  EXPECT_EQ(r.replay_refusals, 0U);
}
