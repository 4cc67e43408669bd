// The frame stamp inside the H.264 stream: encoded as an SEI unit a decoder can skip, found again in an access
// unit, bounded against malformed input.
#include <gtest/gtest.h>

#include <random>

#include <skytrack/videolink/stamp.hpp>

namespace skytrack::videolink {
namespace {

// An IDR access unit as x264 writes it: SPS, PPS, slice (payloads are stand-ins; only NAL types matter here).
std::vector<std::uint8_t> idr_unit() {
  return {0, 0, 0, 1, 0x67, 0x42, 0xC0, 0x1E, 0xDA,  // SPS
          0, 0, 0, 1, 0x68, 0xCE, 0x3C, 0x80,        // PPS
          0, 0, 1, 0x65, 0x88, 0x84, 0x00, 0x21, 0xFF};  // IDR slice, 3-byte start code
}

TEST(VideoStamp, RoundTripsThroughAnAccessUnit) {
  const FrameStamp st{123456789, 1767225600123456};
  const auto au = insert_before_first_slice(idr_unit(), encode_stamp_nal(st));
  const auto found = find_stamp(au);
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(*found, st);
}

TEST(VideoStamp, GoesBeforeTheFirstSliceAfterTheParameterSets) {
  const auto au = insert_before_first_slice(idr_unit(), encode_stamp_nal({1, 2}));
  std::vector<NalType> types;
  for (const auto& u : split_annex_b(au)) types.push_back(u.type(au));
  EXPECT_EQ(types, (std::vector<NalType>{NalType::sps, NalType::pps, NalType::sei, NalType::idr_slice}));
}

TEST(VideoStamp, ZeroRunsAreEscapedSoNoStartCodeAppearsInside) {
  // Ids and times full of zero bytes: without emulation prevention 00 00 01 would split the unit.
  for (const FrameStamp st : {FrameStamp{0, 0}, FrameStamp{1, 0x0000000100000000ULL}, FrameStamp{0x0100000000000003ULL, 3}}) {
    const auto nal = encode_stamp_nal(st);
    for (std::size_t i = 1; i + 2 < nal.size(); ++i) {
      ASSERT_FALSE(nal[i] == 0 && nal[i + 1] == 0 && nal[i + 2] <= 2) << "at byte " << i;  // 00 00 03 is the escape
    }
    std::vector<std::uint8_t> au{0, 0, 0, 1};
    au.insert(au.end(), nal.begin(), nal.end());
    ASSERT_EQ(find_stamp(au), st);
  }
}

TEST(VideoStamp, AnotherUuidOrNoSeiIsNoStamp) {
  EXPECT_FALSE(find_stamp(idr_unit()).has_value());
  auto nal = encode_stamp_nal({7, 8});
  nal[3] ^= 0x01;  // inside the UUID
  std::vector<std::uint8_t> au{0, 0, 1};
  au.insert(au.end(), nal.begin(), nal.end());
  EXPECT_FALSE(find_stamp(au).has_value());
}

TEST(VideoStamp, MalformedUnitsAreRefusedNotOverread) {
  const auto nal = encode_stamp_nal({42, 43});
  for (std::size_t cut = 1; cut < nal.size() - 1; ++cut) {  // every truncation of the SEI
    std::vector<std::uint8_t> au{0, 0, 0, 1};
    au.insert(au.end(), nal.begin(), nal.begin() + static_cast<std::ptrdiff_t>(cut));
    EXPECT_FALSE(find_stamp(au).has_value()) << "cut at " << cut;
  }
  const unsigned seed = 20261216;
  std::mt19937 rng{seed};
  for (int i = 0; i < 2000; ++i) {  // random bytes behind an SEI header: no crash, no stamp by chance
    std::vector<std::uint8_t> au{0, 0, 1, 0x06};
    const auto n = rng() % 80;
    for (unsigned k = 0; k < n; ++k) au.push_back(static_cast<std::uint8_t>(rng()));
    EXPECT_FALSE(find_stamp(au).has_value()) << "seed " << seed << " case " << i;
  }
}

TEST(VideoStamp, UnitWithoutSliceGetsTheStampAppended) {
  const std::vector<std::uint8_t> sps_only{0, 0, 0, 1, 0x67, 0x42};
  const auto au = insert_before_first_slice(sps_only, encode_stamp_nal({5, 6}));
  EXPECT_EQ(find_stamp(au), (FrameStamp{5, 6}));
  EXPECT_EQ(split_annex_b(au).size(), 2U);
}

}  // namespace
}  // namespace skytrack::videolink
