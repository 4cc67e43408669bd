#pragma once
// MAVLink frames: the decoded form, and encoding into bytes.
//
// MAVLink 2 (magic 0xFD), little-endian, CRC-16/MCRF4XX over bytes 1..9+len then CRC_EXTRA:
//   0 magic | 1 len | 2 incompat_flags | 3 compat_flags | 4 seq | 5 sysid | 6 compid | 7..9 msgid (24 bit)
//   | 10.. payload (len bytes, trailing zeros cut, byte 0 never) | crc lo, hi
//   | if incompat_flags & 0x01: link_id | timestamp (48 bit, 10 us since 2015-01-01) | signature (6 bytes)
// MAVLink 1 (magic 0xFE), read only for ids < 256:
//   0 magic | 1 len | 2 seq | 3 sysid | 4 compid | 5 msgid | 6.. payload | crc lo, hi
#include <skytrack/protocol/messages.hpp>
#include <skytrack/shared/expected.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace skytrack::protocol {

class Signer;

inline constexpr std::uint8_t magic_v2 = 0xFD;
inline constexpr std::uint8_t magic_v1 = 0xFE;
inline constexpr std::uint8_t iflag_signed = 0x01;        // the only incompat flag defined
inline constexpr std::size_t header_len_v2 = 10;
inline constexpr std::size_t header_len_v1 = 6;
inline constexpr std::size_t checksum_len = 2;
inline constexpr std::size_t signature_len = 13;          // link_id, 6-byte timestamp, 6-byte signature
inline constexpr std::size_t max_payload_len = 255;
inline constexpr std::size_t max_frame_len = header_len_v2 + max_payload_len + checksum_len + signature_len;

struct SignatureBlock {
  std::uint8_t link_id = 0;
  std::uint64_t timestamp = 0;               // 48 bit, units of 10 us since 2015-01-01 00:00 UTC
  std::array<std::uint8_t, 6> signature{};   // first 6 bytes of the SHA-256
  friend bool operator==(const SignatureBlock&, const SignatureBlock&) = default;
};

// One whole frame whose checksum was verified against the dialect's CRC_EXTRA.
struct Frame {
  std::uint8_t version = 2;          // 1 or 2
  std::uint8_t incompat_flags = 0;   // always 0 for version 1
  std::uint8_t compat_flags = 0;
  std::uint8_t seq = 0;
  std::uint8_t sysid = 0;
  std::uint8_t compid = 0;
  std::uint32_t msgid = 0;
  std::uint8_t payload_len = 0;                   // as on the wire (after truncation)
  std::array<std::uint8_t, max_payload_len> payload{};  // zero-filled after payload_len
  std::uint16_t checksum = 0;
  std::optional<SignatureBlock> signature;        // present iff incompat_flags & iflag_signed
  std::array<std::uint8_t, max_frame_len> raw{};  // the frame's bytes as received
  std::uint16_t raw_len = 0;

  [[nodiscard]] bool is_signed() const { return signature.has_value(); }
  [[nodiscard]] std::span<const std::uint8_t> raw_bytes() const { return {raw.data(), raw_len}; }
  // The bytes the signature covers: header (with magic), payload and checksum.
  [[nodiscard]] std::span<const std::uint8_t> signed_part() const {
    return {raw.data(), header_len_v2 + payload_len + checksum_len};
  }
  // The typed message, or nullopt when msgid is another message.
  template <class M>
  [[nodiscard]] std::optional<M> as() const {
    if (msgid != M::ID) return std::nullopt;
    return M::deserialize(payload);
  }
  [[nodiscard]] std::optional<Message> decode() const { return decode_message(msgid, payload); }
};

enum class FrameError : std::uint8_t {
  incomplete,            // fewer bytes than the header announces
  bad_magic,             // first byte is neither 0xFD nor 0xFE
  unknown_id,            // msgid not in the dialect: its CRC cannot be checked
  bad_crc,               // checksum mismatch
  unknown_incompat_flags,  // a flag this implementation does not understand: must be dropped
};
[[nodiscard]] std::string_view to_string(FrameError e);

// Decodes the one frame that starts at bytes[0]; `consumed` (if given) gets its length in bytes.
[[nodiscard]] expected<Frame, FrameError> decode_frame(std::span<const std::uint8_t> bytes,
                                                       std::size_t* consumed = nullptr);

struct EncodedFrame {
  std::array<std::uint8_t, max_frame_len> bytes{};
  std::size_t size = 0;
  [[nodiscard]] std::span<const std::uint8_t> span() const { return {bytes.data(), size}; }
};

struct FrameHeader {
  std::uint8_t sysid = 0;
  std::uint8_t compid = 0;
  std::uint8_t seq = 0;
};

// MAVLink 2: cuts trailing zeros of `payload` (never byte 0), adds the checksum, and signs when a signer is
// given (the signer's timestamp advances by at least one per call).
[[nodiscard]] EncodedFrame encode_frame(const FrameHeader& header, std::uint32_t msgid, std::uint8_t crc_extra,
                                        std::span<const std::uint8_t> payload, Signer* signer = nullptr);

template <class M>
[[nodiscard]] EncodedFrame encode(const M& message, const FrameHeader& header, Signer* signer = nullptr) {
  const auto payload = message.serialize();
  return encode_frame(header, M::ID, M::CRC_EXTRA, payload, signer);
}
[[nodiscard]] EncodedFrame encode(const Message& message, const FrameHeader& header, Signer* signer = nullptr);

// Gives an unsigned MAVLink 2 frame of the dialect (as encode_frame() made it without a signer) the
// sequence number `seq` and, with a signer, the signed flag and the signature, recomputing the checksum.
// False, and `frame` unchanged, for bytes that are not such a frame.
[[nodiscard]] bool stamp_frame(std::vector<std::uint8_t>& frame, std::uint8_t seq, Signer* signer);

enum class EncodeError : std::uint8_t { id_too_large_for_v1, unknown_id };
[[nodiscard]] std::string_view to_string(EncodeError e);
// MAVLink 1 (for tests and for talking to old peers): ids < 256 only, extensions dropped, no truncation.
[[nodiscard]] expected<EncodedFrame, EncodeError> encode_frame_v1(const FrameHeader& header, std::uint32_t msgid,
                                                                  std::span<const std::uint8_t> payload);

// A sender's identity and sequence counter: one per (system, component) and link.
class Encoder {
 public:
  Encoder(std::uint8_t sysid, std::uint8_t compid, Signer* signer = nullptr)
      : sysid_{sysid}, compid_{compid}, signer_{signer} {}
  template <class M>
  [[nodiscard]] EncodedFrame encode(const M& message) {
    return protocol::encode(message, FrameHeader{sysid_, compid_, seq_++}, signer_);
  }
  [[nodiscard]] EncodedFrame encode(const Message& message) {
    return protocol::encode(message, FrameHeader{sysid_, compid_, seq_++}, signer_);
  }
  // Two steps, for senders that queue frames before they leave (PacedSender): prepare() encodes with
  // neither sequence number nor signature; stamp() gives the frame both as it leaves, so that they
  // follow the order on the wire, not the order of queueing.
  template <class M>
  [[nodiscard]] EncodedFrame prepare(const M& message) const {
    return protocol::encode(message, FrameHeader{sysid_, compid_, 0}, nullptr);
  }
  [[nodiscard]] EncodedFrame prepare(const Message& message) const {
    return protocol::encode(message, FrameHeader{sysid_, compid_, 0}, nullptr);
  }
  [[nodiscard]] bool stamp(std::vector<std::uint8_t>& frame) {
    if (!stamp_frame(frame, seq_, signer_)) return false;
    ++seq_;
    return true;
  }
  void set_signer(Signer* signer) { signer_ = signer; }
  [[nodiscard]] std::uint8_t next_seq() const { return seq_; }
  [[nodiscard]] std::uint8_t sysid() const { return sysid_; }
  [[nodiscard]] std::uint8_t compid() const { return compid_; }

 private:
  std::uint8_t sysid_;
  std::uint8_t compid_;
  std::uint8_t seq_ = 0;
  Signer* signer_;
};

// The frame without its signature (signed flag cleared, checksum recomputed), as tlogs store it.
// Unsigned frames come back unchanged.
[[nodiscard]] EncodedFrame strip_signature(const Frame& frame);

}  // namespace skytrack::protocol
