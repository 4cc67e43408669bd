// The template upload state machines against each other over a simulated slow, lossy channel:
// bit rate, latency, loss, duplication, reordering and outages, all seeded (the seed is printed).
#include <gtest/gtest.h>

#include <deque>
#include <iostream>
#include <random>
#include <utility>

#include "skytrack/transfer/template_upload.hpp"

using namespace std::chrono_literals;
using namespace skytrack;
using namespace skytrack::transfer;
using protocol::SkytrackPixelFormat;

namespace {

TemplateImage textured(std::uint16_t w, std::uint16_t h, std::uint32_t seed) {
  TemplateImage img{w, h, SkytrackPixelFormat::GREY8, std::vector<std::uint8_t>(std::size_t{w} * h)};
  std::mt19937 rng{seed};
  for (auto& b : img.bytes) b = static_cast<std::uint8_t>(rng() & 0xFF);
  // Zero runs at the end of some chunks: data_len, not truncation, must carry their length.
  for (std::size_t i = 0; i < 10 && i < img.bytes.size(); ++i) img.bytes[img.bytes.size() - 1 - i] = 0;
  return img;
}

struct Faults {
  double loss = 0.0;
  double duplicate = 0.0;
  double reorder = 0.0;                 // chance a message is held back by 2..5 message times
  MonoTime outage_from{}, outage_to{};  // everything sent in [from, to) is lost
  // The sender may hand over the next message this long before the link has clocked out the one before
  // (the real sender's token bucket holds one frame; skytrack-link queues it behind the previous one).
  std::chrono::milliseconds sender_ahead{0};
};

// One direction of a slow serial link: messages take bytes*10/bit_rate to clock out, then latency.
template <typename M>
class Channel {
 public:
  Channel(double bit_rate, std::chrono::milliseconds latency, Faults faults, std::uint32_t seed)
      : bit_rate_{bit_rate}, latency_{latency}, faults_{faults}, rng_{seed} {}
  bool idle(MonoTime now) const { return busy_until_ <= now + faults_.sender_ahead; }
  void send(const M& m, std::size_t wire_bytes, MonoTime now) {
    const auto tx = std::chrono::nanoseconds{static_cast<long long>(wire_bytes * 10.0 / bit_rate_ * 1e9)};
    busy_until_ = std::max(busy_until_, now) + tx;
    ++sent_;
    if (now >= faults_.outage_from && now < faults_.outage_to) return;
    if (coin(faults_.loss)) return;
    auto arrive = busy_until_ + latency_;
    if (coin(faults_.reorder)) arrive += tx * (2 + rng_() % 4);
    in_flight_.push_back({arrive, m});
    if (coin(faults_.duplicate)) in_flight_.push_back({arrive + tx, m});
  }
  std::vector<M> deliver(MonoTime now) {
    std::vector<M> out;
    for (auto it = in_flight_.begin(); it != in_flight_.end();) {
      if (it->first <= now) {
        out.push_back(it->second);
        it = in_flight_.erase(it);
      } else {
        ++it;
      }
    }
    return out;
  }
  int sent() const { return sent_; }

 private:
  bool coin(double p) { return std::uniform_real_distribution<double>{0, 1}(rng_) < p; }
  double bit_rate_;
  std::chrono::milliseconds latency_;
  Faults faults_;
  std::mt19937 rng_;
  MonoTime busy_until_{};
  std::deque<std::pair<MonoTime, M>> in_flight_;
  int sent_ = 0;
};

struct Outcome {
  UploadState state;
  std::optional<TemplateImage> received;
  UploadProgress progress;
  double seconds;
};

std::size_t wire_size(const SenderMessage& m) {
  // MAVLink 2 signed framing (25 B) + the truncated payload.
  if (const auto* c = std::get_if<msg::SkytrackTemplateChunk>(&m)) return 25 + 7 + c->data_len;
  return 25 + 20;
}

Outcome upload(const TemplateImage& image, Faults up, Faults down, std::uint32_t seed,
               std::chrono::seconds limit = 300s,
               protocol::SkytrackTransferStatus verdict = protocol::SkytrackTransferStatus::COMPLETE) {
  std::cout << "seed=" << seed << "\n";
  MonoTime now{std::chrono::hours{1}};
  if (up.outage_to != MonoTime{}) {
    up.outage_from += now.time_since_epoch();
    up.outage_to += now.time_since_epoch();
  }
  const MonoTime start = now;
  Channel<SenderMessage> uplink{57600, 40ms, up, seed};
  Channel<msg::SkytrackTemplateAck> downlink{57600, 40ms, down, seed + 1};
  auto sender = make_sender(image, 7, SenderConfig{}, now);
  EXPECT_TRUE(sender.has_value());
  TemplateReceiver receiver;
  std::optional<TemplateImage> got;
  while (sender->state() == UploadState::InProgress && now - start < limit) {
    if (uplink.idle(now)) {
      if (auto m = sender->next(now)) uplink.send(*m, wire_size(*m), now);
    }
    for (const auto& m : uplink.deliver(now)) {
      std::optional<msg::SkytrackTemplateAck> ack;
      if (const auto* b = std::get_if<msg::SkytrackTemplateBegin>(&m)) ack = receiver.on_begin(*b, 255, 190, now);
      if (const auto* c = std::get_if<msg::SkytrackTemplateChunk>(&m)) ack = receiver.on_chunk(*c, now);
      if (auto done = receiver.take_completed()) {
        got = done;
        ack = receiver.finish(verdict);
      }
      if (ack) downlink.send(*ack, 25 + 40, now);
    }
    if (auto ack = receiver.poll(now)) downlink.send(*ack, 25 + 40, now);
    for (const auto& a : downlink.deliver(now)) sender->on_ack(a, now);
    now += 1ms;
  }
  const auto& pr = sender->progress();
  std::cout << "upload " << image.width << "x" << image.height << ": " << to_string(sender->state()) << " after "
            << seconds_between(start, now) << " s (simulated), chunks sent " << pr.chunks_sent << " of "
            << pr.chunks_total << ", begins " << pr.begins_sent << ", acks " << pr.acks_received << "\n";
  return {sender->state(), got, pr, seconds_between(start, now)};
}

}  // namespace

TEST(TemplateUpload, CompletesByteIdenticalOnACleanLinkWithoutRetransmission) {
  const auto image = textured(36, 22, 1);
  const auto r = upload(image, {}, {}, 11);
  ASSERT_EQ(r.state, UploadState::Complete);
  ASSERT_TRUE(r.received);
  EXPECT_EQ(r.received->bytes, image.bytes);
  EXPECT_EQ(r.received->width, 36);
  EXPECT_EQ(r.progress.retransmissions, 0U);
  EXPECT_EQ(r.progress.begins_sent, 1U);
}

// 150 chunks: ACKs come every 16 chunks while later chunks are still on the wire (each takes 40 ms to
// clock out at 57600 bit/s, and the sender is one chunk ahead); the ACK's "missing" bits for those must
// not be taken for losses.
TEST(TemplateUpload, ALargePatchOnACleanLinkNeedsNoRetransmission) {
  const auto image = textured(200, 150, 3);
  Faults up;
  up.sender_ahead = 45ms;
  const auto r = upload(image, up, {}, 13);
  ASSERT_EQ(r.state, UploadState::Complete);
  ASSERT_TRUE(r.received);
  EXPECT_EQ(r.received->bytes, image.bytes);
  EXPECT_EQ(r.progress.chunks_total, 150U);
  EXPECT_EQ(r.progress.retransmissions, 0U);
}

// Issue 11: a second ground-station process whose transfer ids started where the first one's did. A BEGIN
// with the finished transfer's id but other content is a new transfer, applied; the same BEGIN again is
// the finished one (its sender missed the final ACK) and gets COMPLETE again without a second apply.
TEST(TemplateReceiver, ABeginWithAFinishedIdButOtherContentStartsANewTransfer) {
  TemplateReceiver receiver;
  MonoTime now{std::chrono::hours{1}};
  const auto exchange = [&](const TemplateImage& image) {
    auto sender = make_sender(image, 1, SenderConfig{}, now);
    EXPECT_TRUE(sender.has_value());
    std::optional<TemplateImage> got;
    for (int i = 0; i < 1000 && sender->state() == UploadState::InProgress; ++i, now += 10ms) {
      const auto m = sender->next(now);
      if (!m) continue;
      std::optional<msg::SkytrackTemplateAck> ack;
      if (const auto* b = std::get_if<msg::SkytrackTemplateBegin>(&*m)) ack = receiver.on_begin(*b, 255, 190, now);
      if (const auto* c = std::get_if<msg::SkytrackTemplateChunk>(&*m)) ack = receiver.on_chunk(*c, now);
      if (auto done = receiver.take_completed()) {
        got = done;
        ack = receiver.finish(protocol::SkytrackTransferStatus::COMPLETE);
      }
      if (ack) sender->on_ack(*ack, now);
    }
    EXPECT_EQ(sender->state(), UploadState::Complete);
    return got;
  };
  const auto first = textured(36, 22, 1);
  const auto second = textured(28, 16, 2);
  ASSERT_TRUE(exchange(first));
  const auto got = exchange(second);
  ASSERT_TRUE(got) << "the second upload was answered with the first one's COMPLETE and never applied";
  EXPECT_EQ(got->bytes, second.bytes);
  EXPECT_EQ(receiver.stats().transfers_completed, 2U);
  EXPECT_FALSE(exchange(second)) << "a repeat of the finished transfer was applied twice";
  EXPECT_EQ(receiver.stats().transfers_completed, 2U);
}

TEST(TemplateUpload, CompletesOverTwentyPercentLossWithDuplicatesAndReordering) {
  const auto image = textured(64, 64, 2);
  const Faults bad{0.2, 0.05, 0.05};
  for (std::uint32_t seed : {21U, 22U, 23U, 24U, 25U}) {
    const auto r = upload(image, bad, bad, seed);
    ASSERT_EQ(r.state, UploadState::Complete) << "seed " << seed;
    EXPECT_EQ(r.received->bytes, image.bytes) << "seed " << seed;
    // Selective repeat: a lost chunk costs one resend, not the whole patch again.
    EXPECT_LT(r.progress.chunks_sent, 3U * r.progress.chunks_total) << "seed " << seed;
  }
}

TEST(TemplateUpload, ResumesAfterAnOutageInTheMiddle) {
  const auto image = textured(64, 64, 3);
  Faults up{};
  up.outage_from = MonoTime{300ms};
  up.outage_to = MonoTime{20300ms};
  const auto r = upload(image, up, {}, 31);
  ASSERT_EQ(r.state, UploadState::Complete);
  EXPECT_EQ(r.received->bytes, image.bytes);
  EXPECT_GT(r.seconds, 20.0);
  EXPECT_LT(r.seconds, 25.0);  // simulated time: probes back off to 2 s, so it resumes within ~3 s
}

TEST(TemplateUpload, ReportsTheReceiversRejection) {
  const auto image = textured(16, 16, 4);
  const auto r = upload(image, {}, {}, 41, 60s, protocol::SkytrackTransferStatus::REJECTED_ZERO_VARIANCE);
  EXPECT_EQ(r.state, UploadState::Rejected);
}

TEST(TemplateUpload, TimesOutWhenNothingAnswers) {
  const auto image = textured(16, 16, 5);
  Faults dead{};
  dead.loss = 1.0;
  const auto r = upload(image, dead, {}, 51, 200s);
  EXPECT_EQ(r.state, UploadState::TimedOut);
  // Backs off to one probe per max_probe_interval (2 s) instead of flooding the link.
  EXPECT_LE(r.progress.begins_sent, 120U / 2U + 5U);
}

TEST(TemplateSenderFactory, RefusesInconsistentImages) {
  const MonoTime now{};
  TemplateImage empty{};
  EXPECT_EQ(make_sender(empty, 1, {}, now).error(), SenderError::EmptyImage);
  TemplateImage wrong{4, 4, SkytrackPixelFormat::BGR8, std::vector<std::uint8_t>(16)};
  EXPECT_EQ(make_sender(wrong, 1, {}, now).error(), SenderError::SizeMismatch);
  SenderConfig bad_chunk{};
  bad_chunk.chunk_size = 0;
  EXPECT_EQ(make_sender(textured(8, 8, 1), 1, bad_chunk, now).error(), SenderError::BadConfig);
}

TEST(TemplateReceiver, RejectsBeginsThatCannotBeATemplate) {
  TemplateReceiver rx;
  const MonoTime now{};
  msg::SkytrackTemplateBegin b{};
  b.transfer_id = 1;
  b.width = 10;
  b.height = 10;
  b.pixel_format = 0;
  b.byte_count = 100;
  b.chunk_size = 200;
  b.chunk_count = 1;
  using Status = protocol::SkytrackTransferStatus;
  EXPECT_EQ(rx.on_begin(b, 255, 190, now)->status, std::to_underlying(Status::IN_PROGRESS));
  // Each a new transfer: b with one thing wrong.
  const struct {
    const char* what;
    void (*spoil)(msg::SkytrackTemplateBegin&);
    Status answer;
  } cases[] = {
      {"a byte count that is not width x height", [](msg::SkytrackTemplateBegin& x) { x.byte_count = 99; },
       Status::REJECTED_SIZE},
      {"4000 x 4000 px",
       [](msg::SkytrackTemplateBegin& x) {
         x.width = x.height = 4000;
         x.byte_count = 16000000;
         x.chunk_count = 0xFFFF;
       },
       Status::REJECTED_SIZE},
      {"an unknown pixel format", [](msg::SkytrackTemplateBegin& x) { x.pixel_format = 9; }, Status::REJECTED_FORMAT},
  };
  std::uint16_t id = 1;
  for (const auto& c : cases) {
    auto bad = b;
    bad.transfer_id = ++id;
    c.spoil(bad);
    EXPECT_EQ(rx.on_begin(bad, 255, 190, now)->status, std::to_underlying(c.answer)) << c.what;
  }
  EXPECT_EQ(rx.stats().transfers_rejected, 3U);
}

TEST(TemplateReceiver, AnswersChunksOfAnUnknownTransferSoTheSenderStartsOver) {
  TemplateReceiver rx;
  msg::SkytrackTemplateChunk c{};
  c.transfer_id = 9;
  c.data_len = 5;
  const auto ack = rx.on_chunk(c, MonoTime{});
  ASSERT_TRUE(ack);
  EXPECT_EQ(ack->status, std::to_underlying(protocol::SkytrackTransferStatus::UNKNOWN_TRANSFER));

  auto sender = make_sender(textured(8, 8, 1), 9, {}, MonoTime{});
  ASSERT_TRUE(sender);
  (void)sender->next(MonoTime{});
  sender->on_ack(*ack, MonoTime{1s});
  const auto again = sender->next(MonoTime{1s});
  ASSERT_TRUE(again);
  EXPECT_TRUE(std::holds_alternative<msg::SkytrackTemplateBegin>(*again));
}

TEST(TemplateReceiver, DetectsACorruptedPatchByItsCrc) {
  TemplateReceiver rx;
  const MonoTime now{};
  const auto image = textured(10, 10, 6);
  auto sender = make_sender(image, 5, {}, now);
  auto begin = std::get<msg::SkytrackTemplateBegin>(*sender->next(now));
  begin.crc32 ^= 1U;
  (void)rx.on_begin(begin, 255, 190, now);
  const auto chunk = std::get<msg::SkytrackTemplateChunk>(*sender->next(now));
  const auto ack = rx.on_chunk(chunk, now);
  ASSERT_TRUE(ack);
  EXPECT_EQ(ack->status, std::to_underlying(protocol::SkytrackTransferStatus::CRC_MISMATCH));
  EXPECT_FALSE(rx.take_completed());
}
