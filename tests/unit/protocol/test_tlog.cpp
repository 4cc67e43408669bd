#include <gtest/gtest.h>

#include <skytrack/protocol/frame.hpp>
#include <skytrack/protocol/messages.hpp>
#include <skytrack/protocol/signing.hpp>
#include <skytrack/protocol/tlog.hpp>
#include <skytrack/test/paths.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

namespace skytrack::protocol {
namespace {

std::vector<std::uint8_t> read_all(const std::filesystem::path& p) {
  std::ifstream in{p, std::ios::binary};
  return {std::istreambuf_iterator<char>{in}, std::istreambuf_iterator<char>{}};
}

Frame decoded(const EncodedFrame& f) { return *decode_frame(f.span()); }

msg::Statustext text(const char* s) {
  msg::Statustext t;
  t.severity = static_cast<std::uint8_t>(MavSeverity::INFO);
  wire::set_text(t.text, s);
  return t;
}

TEST(Tlog, RecordIsBigEndianMicrosecondsThenTheFrame) {
  test::TempDir dir;
  const auto path = dir / "a.tlog";
  const auto frame = encode(text("hello"), FrameHeader{1, 100, 7});
  {
    auto w = TlogWriter::open(path);
    ASSERT_TRUE(w.has_value());
    ASSERT_TRUE(w->write(0x0102030405060708ULL, frame.span()).has_value());
  }
  const auto bytes = read_all(path);
  ASSERT_EQ(bytes.size(), 8U + frame.size);
  const std::vector<std::uint8_t> stamp{1, 2, 3, 4, 5, 6, 7, 8};
  EXPECT_TRUE(std::equal(stamp.begin(), stamp.end(), bytes.begin()));
  EXPECT_TRUE(std::equal(frame.span().begin(), frame.span().end(), bytes.begin() + 8));
}

TEST(Tlog, WriteThenReadGivesTheSameFramesAndTimes) {
  test::TempDir dir;
  const auto path = dir / "b.tlog";
  std::vector<Frame> written;
  {
    auto w = TlogWriter::open(path);
    ASSERT_TRUE(w.has_value());
    for (std::uint8_t i = 0; i < 50; ++i) {
      msg::SkytrackFrameChunk c;
      c.frame_id = i;
      c.data_len = 3;
      c.data[0] = i;
      written.push_back(decoded(encode(c, FrameHeader{1, 100, i})));
      ASSERT_TRUE(w->write(1767225600000000ULL + i * 1000ULL, written.back()).has_value());
    }
  }
  auto r = TlogReader::open(path);
  ASSERT_TRUE(r.has_value());
  std::size_t n = 0;
  while (auto rec = r->next()) {
    ASSERT_LT(n, written.size());
    EXPECT_EQ(rec->unix_us, 1767225600000000ULL + n * 1000ULL);
    EXPECT_EQ(rec->frame.as<msg::SkytrackFrameChunk>(), written[n].as<msg::SkytrackFrameChunk>());
    ++n;
  }
  EXPECT_EQ(n, written.size());
  EXPECT_FALSE(r->stats().truncated_tail);
}

TEST(Tlog, SignaturesAreStrippedAndTheChecksumStillHolds) {
  test::TempDir dir;
  const auto path = dir / "c.tlog";
  FakeClock clock;
  auto signer = Signer::create(SigningKey::from_passphrase("k"), 1, clock);
  const auto signed_frame = decoded(encode(text("signed"), FrameHeader{255, 190, 1}, &*signer));
  ASSERT_TRUE(signed_frame.is_signed());
  {
    auto w = TlogWriter::open(path);
    ASSERT_TRUE(w->write(1, signed_frame).has_value());
  }
  EXPECT_EQ(read_all(path).size(), 8U + signed_frame.raw_len - signature_len);
  auto r = TlogReader::open(path);
  const auto rec = r->next();
  ASSERT_TRUE(rec.has_value());
  EXPECT_FALSE(rec->frame.is_signed());
  EXPECT_EQ(rec->frame.incompat_flags, 0);
  EXPECT_EQ(wire::text(rec->frame.as<msg::Statustext>()->text), "signed");
}

TEST(Tlog, ReaderToleratesATruncatedTail) {
  test::TempDir dir;
  const auto path = dir / "d.tlog";
  {
    auto w = TlogWriter::open(path);
    for (std::uint8_t i = 0; i < 3; ++i) ASSERT_TRUE(w->write(100U + i, encode(text("x"), FrameHeader{1, 1, i}).span()));
  }
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 4);
  auto r = TlogReader::open(path);
  int n = 0;
  while (r->next()) ++n;
  EXPECT_EQ(n, 2);
  EXPECT_TRUE(r->stats().truncated_tail);
}

TEST(Tlog, ReaderSkipsADamagedRecord) {
  test::TempDir dir;
  const auto path = dir / "e.tlog";
  {
    auto w = TlogWriter::open(path);
    for (std::uint8_t i = 0; i < 3; ++i) ASSERT_TRUE(w->write(100U + i, encode(text("abc"), FrameHeader{1, 1, i}).span()));
  }
  auto bytes = read_all(path);
  const std::size_t record = bytes.size() / 3;
  bytes[record + 8 + 12] ^= 0x55;  // a payload byte of the second frame
  std::ofstream{path, std::ios::binary | std::ios::trunc}.write(reinterpret_cast<const char*>(bytes.data()),
                                                                 static_cast<std::streamsize>(bytes.size()));
  auto r = TlogReader::open(path);
  std::vector<std::uint64_t> stamps;
  while (auto rec = r->next()) stamps.push_back(rec->unix_us);
  EXPECT_EQ(stamps, (std::vector<std::uint64_t>{100, 102}));
  EXPECT_GT(r->stats().skipped_bytes, 0U);
}

TEST(Tlog, OpenErrorsAreValues) {
  EXPECT_EQ(TlogReader::open("/nonexistent/x.tlog").error(), TlogError::cannot_open);
  EXPECT_EQ(TlogWriter::open("/nonexistent/x.tlog").error(), TlogError::cannot_open);
  test::TempDir dir;
  auto w = TlogWriter::open(dir / "f.tlog");
  const std::vector<std::uint8_t> junk{1, 2, 3};
  EXPECT_EQ(w->write(0, junk).error(), TlogError::not_a_frame);
}

}  // namespace
}  // namespace skytrack::protocol
