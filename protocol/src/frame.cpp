#include <skytrack/protocol/crc.hpp>
#include <skytrack/protocol/frame.hpp>
#include <skytrack/protocol/registry.hpp>
#include <skytrack/protocol/signing.hpp>

#include <algorithm>

namespace skytrack::protocol {

std::string_view to_string(FrameError e) {
  switch (e) {
    case FrameError::incomplete: return "incomplete frame";
    case FrameError::bad_magic: return "no MAVLink start byte";
    case FrameError::unknown_id: return "message id not in the dialect";
    case FrameError::bad_crc: return "bad checksum";
    case FrameError::unknown_incompat_flags: return "unknown incompatibility flags";
  }
  return "unknown frame error";
}

std::string_view to_string(EncodeError e) {
  switch (e) {
    case EncodeError::id_too_large_for_v1: return "message id does not fit MAVLink 1";
    case EncodeError::unknown_id: return "message id not in the dialect";
  }
  return "unknown encode error";
}

namespace {

std::uint16_t checksum_of(std::span<const std::uint8_t> covered, std::uint8_t crc_extra) {
  return crc16_accumulate(crc_extra, crc16_mcrf4xx(covered));
}

std::uint64_t read_u48(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 5; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

}  // namespace

expected<Frame, FrameError> decode_frame(std::span<const std::uint8_t> bytes, std::size_t* consumed) {
  if (bytes.empty()) return unexpected(FrameError::incomplete);
  const std::uint8_t magic = bytes[0];
  if (magic != magic_v2 && magic != magic_v1) return unexpected(FrameError::bad_magic);
  const bool v2 = magic == magic_v2;
  const std::size_t header_len = v2 ? header_len_v2 : header_len_v1;
  if (bytes.size() < header_len) return unexpected(FrameError::incomplete);

  Frame f;
  f.version = v2 ? 2 : 1;
  f.payload_len = bytes[1];
  if (v2) {
    f.incompat_flags = bytes[2];
    f.compat_flags = bytes[3];
    f.seq = bytes[4];
    f.sysid = bytes[5];
    f.compid = bytes[6];
    f.msgid = static_cast<std::uint32_t>(bytes[7]) | (static_cast<std::uint32_t>(bytes[8]) << 8) |
              (static_cast<std::uint32_t>(bytes[9]) << 16);
  } else {
    f.seq = bytes[2];
    f.sysid = bytes[3];
    f.compid = bytes[4];
    f.msgid = bytes[5];
  }
  const MessageInfo* info = find_message(f.msgid);
  if (info == nullptr) return unexpected(FrameError::unknown_id);

  const bool signed_frame = v2 && (f.incompat_flags & iflag_signed) != 0;
  const std::size_t covered = header_len + f.payload_len;
  const std::size_t total = covered + checksum_len + (signed_frame ? signature_len : 0);
  if (bytes.size() < total) return unexpected(FrameError::incomplete);

  f.checksum = static_cast<std::uint16_t>(bytes[covered] | (bytes[covered + 1] << 8));
  if (checksum_of(bytes.subspan(1, covered - 1), info->crc_extra) != f.checksum) {
    return unexpected(FrameError::bad_crc);
  }
  if (consumed != nullptr) *consumed = total;
  if ((f.incompat_flags & ~iflag_signed) != 0) return unexpected(FrameError::unknown_incompat_flags);

  std::copy_n(bytes.begin() + static_cast<std::ptrdiff_t>(header_len), f.payload_len, f.payload.begin());
  if (signed_frame) {
    const std::uint8_t* s = bytes.data() + covered + checksum_len;
    SignatureBlock block;
    block.link_id = s[0];
    block.timestamp = read_u48(s + 1);
    std::copy_n(s + 7, block.signature.size(), block.signature.begin());
    f.signature = block;
  }
  std::copy_n(bytes.begin(), total, f.raw.begin());
  f.raw_len = static_cast<std::uint16_t>(total);
  return f;
}

EncodedFrame encode_frame(const FrameHeader& header, std::uint32_t msgid, std::uint8_t crc_extra,
                          std::span<const std::uint8_t> payload, Signer* signer) {
  std::size_t len = std::min(payload.size(), max_payload_len);
  while (len > 1 && payload[len - 1] == 0) --len;  // trailing-zero truncation; byte 0 stays

  EncodedFrame out;
  auto& b = out.bytes;
  b[0] = magic_v2;
  b[1] = static_cast<std::uint8_t>(len);
  b[2] = signer != nullptr ? iflag_signed : 0;
  b[3] = 0;
  b[4] = header.seq;
  b[5] = header.sysid;
  b[6] = header.compid;
  b[7] = static_cast<std::uint8_t>(msgid & 0xFF);
  b[8] = static_cast<std::uint8_t>((msgid >> 8) & 0xFF);
  b[9] = static_cast<std::uint8_t>((msgid >> 16) & 0xFF);
  std::copy_n(payload.begin(), len, b.begin() + header_len_v2);
  const std::size_t covered = header_len_v2 + len;
  const std::uint16_t crc = checksum_of(std::span<const std::uint8_t>{b}.subspan(1, covered - 1), crc_extra);
  b[covered] = static_cast<std::uint8_t>(crc & 0xFF);
  b[covered + 1] = static_cast<std::uint8_t>(crc >> 8);
  out.size = covered + checksum_len;
  if (signer != nullptr) {
    const auto block = signer->sign(out.span());
    std::copy(block.begin(), block.end(), b.begin() + static_cast<std::ptrdiff_t>(out.size));
    out.size += signature_len;
  }
  return out;
}

EncodedFrame encode(const Message& message, const FrameHeader& header, Signer* signer) {
  const auto payload = serialize_message(message);
  const MessageInfo* info = find_message(message_id(message));
  return encode_frame(header, info->id, info->crc_extra, std::span{payload.bytes}.first(payload.size), signer);
}

bool stamp_frame(std::vector<std::uint8_t>& frame, std::uint8_t seq, Signer* signer) {
  if (frame.size() < header_len_v2 + checksum_len || frame[0] != magic_v2 || frame[2] != 0) return false;
  const std::size_t covered = header_len_v2 + frame[1];
  if (frame.size() != covered + checksum_len) return false;
  const std::uint32_t msgid = static_cast<std::uint32_t>(frame[7]) | (static_cast<std::uint32_t>(frame[8]) << 8) |
                              (static_cast<std::uint32_t>(frame[9]) << 16);
  const MessageInfo* info = find_message(msgid);
  if (info == nullptr) return false;
  frame[2] = signer != nullptr ? iflag_signed : 0;
  frame[4] = seq;
  const std::uint16_t crc = checksum_of(std::span<const std::uint8_t>{frame}.subspan(1, covered - 1), info->crc_extra);
  frame[covered] = static_cast<std::uint8_t>(crc & 0xFF);
  frame[covered + 1] = static_cast<std::uint8_t>(crc >> 8);
  if (signer != nullptr) {
    const auto block = signer->sign(frame);
    frame.insert(frame.end(), block.begin(), block.end());
  }
  return true;
}

expected<EncodedFrame, EncodeError> encode_frame_v1(const FrameHeader& header, std::uint32_t msgid,
                                                    std::span<const std::uint8_t> payload) {
  if (msgid > 255) return unexpected(EncodeError::id_too_large_for_v1);
  const MessageInfo* info = find_message(msgid);
  if (info == nullptr) return unexpected(EncodeError::unknown_id);
  EncodedFrame out;
  auto& b = out.bytes;
  const std::size_t len = info->min_len;
  b[0] = magic_v1;
  b[1] = static_cast<std::uint8_t>(len);
  b[2] = header.seq;
  b[3] = header.sysid;
  b[4] = header.compid;
  b[5] = static_cast<std::uint8_t>(msgid);
  std::copy_n(payload.begin(), std::min(len, payload.size()), b.begin() + header_len_v1);
  const std::size_t covered = header_len_v1 + len;
  const std::uint16_t crc = checksum_of(std::span<const std::uint8_t>{b}.subspan(1, covered - 1), info->crc_extra);
  b[covered] = static_cast<std::uint8_t>(crc & 0xFF);
  b[covered + 1] = static_cast<std::uint8_t>(crc >> 8);
  out.size = covered + checksum_len;
  return out;
}

EncodedFrame strip_signature(const Frame& frame) {
  EncodedFrame out;
  if (!frame.is_signed()) {
    std::copy_n(frame.raw.begin(), frame.raw_len, out.bytes.begin());
    out.size = frame.raw_len;
    return out;
  }
  const MessageInfo* info = find_message(frame.msgid);
  const std::size_t covered = header_len_v2 + frame.payload_len;
  std::copy_n(frame.raw.begin(), covered, out.bytes.begin());
  out.bytes[2] = static_cast<std::uint8_t>(out.bytes[2] & ~iflag_signed);
  const std::uint8_t crc_extra = info != nullptr ? info->crc_extra : 0;
  const std::uint16_t crc =
      checksum_of(std::span<const std::uint8_t>{out.bytes}.subspan(1, covered - 1), crc_extra);
  out.bytes[covered] = static_cast<std::uint8_t>(crc & 0xFF);
  out.bytes[covered + 1] = static_cast<std::uint8_t>(crc >> 8);
  out.size = covered + checksum_len;
  return out;
}

}  // namespace skytrack::protocol
