#include "skytrack/transfer/template_upload.hpp"

#include <algorithm>
#include <cstring>
#include <utility>

#include "skytrack/protocol/crc.hpp"

namespace skytrack::transfer {
namespace {

using std::chrono::duration_cast;
using std::chrono::milliseconds;
using std::chrono::nanoseconds;

constexpr std::size_t kChunkData = sizeof(msg::SkytrackTemplateChunk{}.data);
constexpr std::size_t kMissingBits = sizeof(msg::SkytrackTemplateAck{}.missing) * 8;

using protocol::SkytrackPixelFormat;
using Status = protocol::SkytrackTransferStatus;

bool same_transfer(const msg::SkytrackTemplateBegin& a, const msg::SkytrackTemplateBegin& b) {
  return a.transfer_id == b.transfer_id && a.width == b.width && a.height == b.height &&
         a.pixel_format == b.pixel_format && a.byte_count == b.byte_count && a.crc32 == b.crc32 &&
         a.chunk_size == b.chunk_size && a.chunk_count == b.chunk_count;
}

std::uint16_t chunk_count_for(std::size_t bytes, std::size_t chunk_size) {
  return static_cast<std::uint16_t>((bytes + chunk_size - 1) / chunk_size);
}

}  // namespace

std::optional<int> bytes_per_pixel(std::uint8_t format) {
  switch (static_cast<SkytrackPixelFormat>(format)) {
    case SkytrackPixelFormat::GREY8: return 1;
    case SkytrackPixelFormat::BGR8: return 3;
  }
  return std::nullopt;
}

std::string_view to_string(UploadState s) {
  switch (s) {
    case UploadState::InProgress: return "in progress";
    case UploadState::Complete: return "complete";
    case UploadState::Rejected: return "rejected";
    case UploadState::TimedOut: return "timed out";
  }
  return "?";
}

std::string_view to_string(SenderError e) {
  switch (e) {
    case SenderError::EmptyImage: return "template image is empty";
    case SenderError::SizeMismatch: return "template byte count does not match width x height x bytes per pixel";
    case SenderError::TooLarge: return "template has more chunks than one transfer can carry (65535)";
    case SenderError::BadFormat: return "unknown pixel format";
    case SenderError::BadConfig: return "bad sender configuration";
  }
  return "?";
}

FieldErrors SenderConfig::validate() const {
  FieldErrors bad;
  if (chunk_size == 0 || chunk_size > kChunkData) bad.push_back({"chunk_size", "must be in [1, 200]"});
  if (initial_rtt.count() <= 0) bad.push_back({"initial_rtt", "must be positive"});
  if (max_probe_interval < initial_rtt) bad.push_back({"max_probe_interval", "must be at least initial_rtt"});
  if (give_up_after <= max_probe_interval) {
    bad.push_back({"give_up_after", "must be longer than max_probe_interval"});
  }
  return bad;
}

skytrack::expected<TemplateSender, SenderError> make_sender(TemplateImage image, std::uint16_t transfer_id,
                                                            SenderConfig config, MonoTime now) {
  if (!config.validate().empty()) return skytrack::unexpected(SenderError::BadConfig);
  const auto bpp = bytes_per_pixel(static_cast<std::uint8_t>(image.format));
  if (!bpp) return skytrack::unexpected(SenderError::BadFormat);
  if (image.width == 0 || image.height == 0 || image.bytes.empty()) return skytrack::unexpected(SenderError::EmptyImage);
  if (image.bytes.size() != std::size_t{image.width} * image.height * static_cast<std::size_t>(*bpp))
    return skytrack::unexpected(SenderError::SizeMismatch);
  if ((image.bytes.size() + config.chunk_size - 1) / config.chunk_size > 0xFFFF)
    return skytrack::unexpected(SenderError::TooLarge);
  return TemplateSender{std::move(image), transfer_id, config, now};
}

// ---------------------------------------------------------------------------------------------- sender

TemplateSender::TemplateSender(TemplateImage image, std::uint16_t transfer_id, SenderConfig config, MonoTime now)
    : image_{std::move(image)},
      transfer_id_{transfer_id},
      config_{config},
      crc_{protocol::crc32(image_.bytes)},
      chunks_(chunk_count_for(image_.bytes.size(), config.chunk_size)),
      started_{now},
      last_ack_{now},
      probe_interval_{config.initial_rtt * 2},
      srtt_{config.initial_rtt} {
  progress_.chunks_total = static_cast<std::uint16_t>(chunks_.size());
}

nanoseconds TemplateSender::rto() const { return 2 * srtt_ + milliseconds{100}; }

bool TemplateSender::chunk_due(const Chunk& c, MonoTime now) const {
  if (c.acked) return false;
  if (!c.last_sent) return true;
  // Reported missing by an ACK that was generated after this copy could have arrived: send again,
  // but never twice within one round trip.
  return c.reported_missing && now - *c.last_sent >= srtt_;
}

msg::SkytrackTemplateBegin TemplateSender::make_begin() const {
  msg::SkytrackTemplateBegin b{};
  b.target_system = config_.target_system;
  b.target_component = config_.target_component;
  b.transfer_id = transfer_id_;
  b.width = image_.width;
  b.height = image_.height;
  b.pixel_format = static_cast<std::uint8_t>(image_.format);
  b.byte_count = static_cast<std::uint32_t>(image_.bytes.size());
  b.crc32 = crc_;
  b.chunk_size = config_.chunk_size;
  b.chunk_count = static_cast<std::uint16_t>(chunks_.size());
  b.flags = config_.flags;
  if (const auto& at = config_.placement) {
    b.frame_id = at->frame_id;
    b.box_x = at->x;
    b.box_y = at->y;
    b.box_width = at->width;
    b.box_height = at->height;
  }
  return b;
}

msg::SkytrackTemplateChunk TemplateSender::make_chunk(std::uint16_t index) const {
  msg::SkytrackTemplateChunk c{};
  c.target_system = config_.target_system;
  c.target_component = config_.target_component;
  c.transfer_id = transfer_id_;
  c.chunk_index = index;
  const std::size_t offset = std::size_t{index} * config_.chunk_size;
  const std::size_t len = std::min<std::size_t>(config_.chunk_size, image_.bytes.size() - offset);
  c.data_len = static_cast<std::uint8_t>(len);
  std::memcpy(c.data.data(), image_.bytes.data() + offset, len);
  return c;
}

std::optional<SenderMessage> TemplateSender::next(MonoTime now) {
  if (state_ != UploadState::InProgress) return std::nullopt;
  if (now - last_ack_ >= config_.give_up_after) {
    state_ = UploadState::TimedOut;
    return std::nullopt;
  }
  const auto send_begin = [&]() -> std::optional<SenderMessage> {
    if (!first_begin_) first_begin_ = now;
    last_begin_ = now;
    last_send_ = now;
    ++progress_.begins_sent;
    progress_.bytes_sent += 20;
    return make_begin();
  };
  if (!last_begin_) return send_begin();
  // Until the receiver has answered the BEGIN, repeat it (backing off) between chunks: a lost BEGIN would
  // otherwise make every chunk useless.
  if (!begin_acked_ && now - *last_begin_ >= probe_interval_) {
    probe_interval_ = std::min<nanoseconds>(probe_interval_ * 2, config_.max_probe_interval);
    return send_begin();
  }
  for (std::size_t i = 0; i < chunks_.size(); ++i) {
    Chunk& c = chunks_[i];
    if (!chunk_due(c, now)) continue;
    if (c.last_sent) ++progress_.retransmissions;
    c.last_sent = now;
    last_send_ = now;
    c.reported_missing = false;
    ++progress_.chunks_sent;
    auto chunk = make_chunk(static_cast<std::uint16_t>(i));
    progress_.bytes_sent += chunk.data_len;
    return chunk;
  }
  // Everything sent, no verdict yet: ask what the receiver has (the final ACK or the last report may be
  // lost, or the link may be down), backing off.
  const MonoTime quiet_since = std::max({last_ack_, *last_begin_, last_send_});
  if (now - quiet_since >= std::max(probe_interval_, rto())) {
    probe_interval_ = std::min<nanoseconds>(probe_interval_ * 2, config_.max_probe_interval);
    return send_begin();
  }
  return std::nullopt;
}

MonoTime TemplateSender::next_wakeup() const {
  if (state_ != UploadState::InProgress || !last_begin_) return started_;
  MonoTime wake = std::max({last_ack_, *last_begin_, last_send_}) + std::max(probe_interval_, rto());
  if (!begin_acked_) wake = std::min(wake, *last_begin_ + probe_interval_);
  for (const Chunk& c : chunks_) {
    if (c.acked) continue;
    if (!c.last_sent) return *last_begin_;  // due at once
    if (c.reported_missing) wake = std::min(wake, *c.last_sent + srtt_);
  }
  return std::min(wake, last_ack_ + config_.give_up_after);
}

void TemplateSender::on_ack(const msg::SkytrackTemplateAck& ack, MonoTime now) {
  if (ack.transfer_id != transfer_id_ || state_ != UploadState::InProgress) return;
  ++progress_.acks_received;
  if (!begin_acked_ && last_begin_) {
    const nanoseconds sample = now - *last_begin_;
    srtt_ = progress_.acks_received == 1 ? sample : (7 * srtt_ + sample) / 8;
  }
  begin_acked_ = true;
  last_ack_ = now;
  probe_interval_ = rto();
  progress_.rtt = duration_cast<milliseconds>(srtt_);

  switch (static_cast<Status>(ack.status)) {
    case Status::IN_PROGRESS: break;
    case Status::COMPLETE:
      for (Chunk& c : chunks_) c.acked = true;
      progress_.chunks_acked = progress_.chunks_total;
      state_ = UploadState::Complete;
      return;
    case Status::UNKNOWN_TRANSFER:
      // The receiver has no such transfer (it restarted, or dropped it): start over from BEGIN.
      for (Chunk& c : chunks_) c = Chunk{};
      begin_acked_ = false;
      last_begin_.reset();
      progress_.chunks_acked = 0;
      return;
    default:
      remote_status_ = static_cast<Status>(ack.status);
      state_ = UploadState::Rejected;
      return;
  }
  const std::size_t base = std::min<std::size_t>(ack.base_index, chunks_.size());
  const auto missing = [&](std::size_t bit) { return ((ack.missing[bit / 8] >> (bit % 8)) & 1U) != 0; };
  // The latest send time among the chunks this report says arrived. The link keeps order (mostly), so a
  // chunk sent before one that arrived was lost; a chunk sent after it may still be on the wire — the
  // ACK is made when a chunk arrives, while later ones are still clocking out at the line rate, which
  // the BEGIN's round trip (srtt) does not include.
  std::optional<MonoTime> newest_arrived;
  const auto arrived = [&](const Chunk& c) {
    if (c.last_sent && (!newest_arrived || *c.last_sent > *newest_arrived)) newest_arrived = c.last_sent;
  };
  for (std::size_t i = 0; i < base; ++i) arrived(chunks_[i]);
  for (std::size_t bit = 0; bit < kMissingBits && base + bit < chunks_.size(); ++bit) {
    if (!missing(bit)) arrived(chunks_[base + bit]);
  }
  for (std::size_t i = 0; i < base; ++i) chunks_[i].acked = true;
  for (std::size_t bit = 0; bit < kMissingBits && base + bit < chunks_.size(); ++bit) {
    Chunk& c = chunks_[base + bit];
    if (!missing(bit)) {
      c.acked = true;
    } else if (c.last_sent && ((newest_arrived && *c.last_sent < *newest_arrived) || *c.last_sent + rto() <= now)) {
      // Overtaken by a later chunk that arrived, or out longer than a round trip with margin (the tail,
      // or a link that reorders): it was lost.
      c.reported_missing = true;
    }
  }
  progress_.chunks_acked = static_cast<std::uint16_t>(std::count_if(chunks_.begin(), chunks_.end(),
                                                                    [](const Chunk& c) { return c.acked; }));
}

// -------------------------------------------------------------------------------------------- receiver

TemplateReceiver::TemplateReceiver(ReceiverConfig config) : config_{config} {}

std::optional<Status> TemplateReceiver::check_begin(const msg::SkytrackTemplateBegin& b) const {
  const auto bpp = bytes_per_pixel(b.pixel_format);
  if (!bpp) return Status::REJECTED_FORMAT;
  if (b.width < config_.min_side_px || b.height < config_.min_side_px || b.width > config_.max_side_px ||
      b.height > config_.max_side_px)
    return Status::REJECTED_SIZE;
  const std::uint64_t expect = std::uint64_t{b.width} * b.height * static_cast<std::uint64_t>(*bpp);
  if (b.byte_count != expect || b.byte_count > config_.max_bytes) return Status::REJECTED_SIZE;
  if (b.chunk_size == 0 || b.chunk_size > kChunkData) return Status::REJECTED_SIZE;
  if (b.chunk_count != chunk_count_for(b.byte_count, b.chunk_size)) return Status::REJECTED_SIZE;
  return std::nullopt;
}

msg::SkytrackTemplateAck TemplateReceiver::make_ack(const Active& a, Status status) const {
  msg::SkytrackTemplateAck ack{};
  ack.target_system = a.sender_system;
  ack.target_component = a.sender_component;
  ack.transfer_id = a.begin.transfer_id;
  ack.status = std::to_underlying(status);
  ack.received_count = a.received;
  const auto first_missing = std::find(a.have.begin(), a.have.end(), false);
  const std::size_t base = static_cast<std::size_t>(first_missing - a.have.begin());
  ack.base_index = static_cast<std::uint16_t>(base);
  for (std::size_t bit = 0; bit < kMissingBits && base + bit < a.have.size(); ++bit) {
    if (!a.have[base + bit]) ack.missing[bit / 8] = static_cast<std::uint8_t>(ack.missing[bit / 8] | (1U << (bit % 8)));
  }
  return ack;
}

msg::SkytrackTemplateAck TemplateReceiver::make_final_ack(const Finished& f) const {
  msg::SkytrackTemplateAck ack{};
  ack.target_system = f.sender_system;
  ack.target_component = f.sender_component;
  ack.transfer_id = f.begin.transfer_id;
  ack.status = std::to_underlying(f.status);
  ack.received_count = f.status == Status::COMPLETE ? f.begin.chunk_count : 0;
  ack.base_index = f.status == Status::COMPLETE ? f.begin.chunk_count : 0;
  return ack;
}

std::optional<msg::SkytrackTemplateAck> TemplateReceiver::on_begin(const msg::SkytrackTemplateBegin& begin,
                                                                   std::uint8_t sender_system,
                                                                   std::uint8_t sender_component, MonoTime now) {
  if (finished_ && same_transfer(finished_->begin, begin)) return make_final_ack(*finished_);
  if (active_ && same_transfer(active_->begin, begin)) {
    active_->last_ack = now;
    active_->since_ack = 0;
    return make_ack(*active_, Status::IN_PROGRESS);  // a probe: report what we have
  }
  if (auto reject = check_begin(begin)) {
    ++stats_.transfers_rejected;
    active_.reset();
    finished_ = Finished{begin, *reject, sender_system, sender_component};
    return make_final_ack(*finished_);
  }
  ++stats_.transfers_started;
  Active a;
  a.begin = begin;
  a.sender_system = sender_system;
  a.sender_component = sender_component;
  a.bytes.assign(begin.byte_count, 0);
  a.have.assign(begin.chunk_count, false);
  a.last_chunk = now;
  a.last_ack = now;
  active_ = std::move(a);
  completed_.reset();
  return make_ack(*active_, Status::IN_PROGRESS);
}

std::optional<msg::SkytrackTemplateAck> TemplateReceiver::on_chunk(const msg::SkytrackTemplateChunk& chunk,
                                                                   MonoTime now) {
  if (finished_ && finished_->begin.transfer_id == chunk.transfer_id &&
      !(active_ && active_->begin.transfer_id == chunk.transfer_id)) {
    ++stats_.chunks_duplicate;
    return std::nullopt;  // the sender's probe (BEGIN) gets the final ACK again
  }
  if (!active_ || active_->begin.transfer_id != chunk.transfer_id) {
    ++stats_.chunks_invalid;
    // Tell the sender we hold no such transfer, so it starts over with BEGIN (e.g. after our restart).
    msg::SkytrackTemplateAck ack{};
    ack.transfer_id = chunk.transfer_id;
    ack.status = std::to_underlying(Status::UNKNOWN_TRANSFER);
    return ack;
  }
  Active& a = *active_;
  const std::size_t index = chunk.chunk_index;
  const std::size_t offset = index * a.begin.chunk_size;
  if (index >= a.have.size() || chunk.data_len != std::min<std::size_t>(a.begin.chunk_size, a.bytes.size() - offset)) {
    ++stats_.chunks_invalid;
    return std::nullopt;
  }
  if (a.have[index] || a.assembled) {
    ++stats_.chunks_duplicate;
    return std::nullopt;
  }
  std::memcpy(a.bytes.data() + offset, chunk.data.data(), chunk.data_len);
  a.have[index] = true;
  ++a.received;
  ++a.since_ack;
  ++stats_.chunks_received;
  a.last_chunk = now;
  if (a.received == a.have.size()) {
    if (protocol::crc32(a.bytes) != a.begin.crc32) {
      ++stats_.crc_mismatches;
      finished_ = Finished{a.begin, Status::CRC_MISMATCH, a.sender_system, a.sender_component};
      active_.reset();
      return make_final_ack(*finished_);
    }
    a.assembled = true;
    flags_ = a.begin.flags;
    completed_begin_ = a.begin;
    completed_ = TemplateImage{a.begin.width, a.begin.height, static_cast<SkytrackPixelFormat>(a.begin.pixel_format),
                               a.bytes};
    return std::nullopt;  // the caller's verdict (finish) is the ACK
  }
  // A chunk beyond the next expected one opens a hole: report it now (at most once per hole_ack_interval)
  // so the sender can resend while it is still sending, instead of after the tail.
  const auto signed_index = static_cast<std::ptrdiff_t>(index);
  const bool new_hole = signed_index > a.highest_seen + 1 && now - a.last_ack >= config_.hole_ack_interval;
  a.highest_seen = std::max(a.highest_seen, signed_index);
  if (a.since_ack >= config_.ack_every || index + 1 == a.have.size() || new_hole) {
    a.since_ack = 0;
    a.last_ack = now;
    return make_ack(a, Status::IN_PROGRESS);
  }
  return std::nullopt;
}

std::optional<msg::SkytrackTemplateAck> TemplateReceiver::poll(MonoTime now) {
  if (!active_ || active_->assembled) return std::nullopt;
  Active& a = *active_;
  if (now - a.last_chunk >= config_.abandon_after) {
    finished_ = Finished{a.begin, Status::ABORTED, a.sender_system, a.sender_component};
    active_.reset();
    return std::nullopt;
  }
  if (a.since_ack > 0 && now - a.last_chunk >= config_.gap_ack_after) {
    a.since_ack = 0;
    a.last_ack = now;
    return make_ack(a, Status::IN_PROGRESS);
  }
  return std::nullopt;
}

std::optional<TemplateImage> TemplateReceiver::take_completed() {
  auto out = std::move(completed_);
  completed_.reset();
  return out;
}

msg::SkytrackTemplateAck TemplateReceiver::finish(Status final_status) {
  if (!active_ || !active_->assembled) {
    msg::SkytrackTemplateAck ack{};
    ack.status = std::to_underlying(Status::ABORTED);
    return ack;
  }
  const Active& a = *active_;
  finished_ = Finished{a.begin, final_status, a.sender_system, a.sender_component};
  if (final_status == Status::COMPLETE) {
    ++stats_.transfers_completed;
  } else {
    ++stats_.transfers_rejected;
  }
  active_.reset();
  return make_final_ack(*finished_);
}

}  // namespace skytrack::transfer
