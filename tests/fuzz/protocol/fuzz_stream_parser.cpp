// libFuzzer target: arbitrary bytes through StreamParser (fed in pieces the input chooses), every frame it
// yields through the signature Verifier, the typed decoder, strip_signature and a re-encode. Properties
// checked (a violation traps): a yielded frame decodes again from its own raw bytes to the same payload,
// and re-encoding its payload gives a frame that decodes to the same payload.
#include <skytrack/protocol/frame.hpp>
#include <skytrack/protocol/parser.hpp>
#include <skytrack/protocol/registry.hpp>
#include <skytrack/protocol/signing.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>

namespace {

using namespace skytrack::protocol;

void check(bool ok) {
  if (!ok) __builtin_trap();
}

void exercise(const Frame& f, Verifier& verifier) {
  (void)verifier.check(f);
  (void)f.decode();
  const MessageInfo* info = find_message(f.msgid);
  check(info != nullptr);
  const auto again = decode_frame(f.raw_bytes());
  check(again.has_value() && again->payload == f.payload && again->msgid == f.msgid);
  const auto stripped = strip_signature(f);
  const auto unsigned_again = decode_frame(stripped.span());
  check(unsigned_again.has_value() && !unsigned_again->is_signed() && unsigned_again->payload == f.payload);
  const auto re = encode_frame(FrameHeader{f.sysid, f.compid, f.seq}, f.msgid, info->crc_extra,
                               std::span{f.payload}.first(info->max_len));
  const auto back = decode_frame(re.span());
  check(back.has_value());
  // Bytes past max_len are not part of the message: compare what the message defines.
  check(std::equal(back->payload.begin(), back->payload.begin() + info->max_len, f.payload.begin()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // An exactly-sized heap copy, so the sanitizer sees any read past the end (reference: fuzzing notes).
  auto copy = std::make_unique<std::uint8_t[]>(size);
  if (size > 0) std::memcpy(copy.get(), data, size);
  const std::span<const std::uint8_t> bytes{copy.get(), size};

  skytrack::FakeClock clock;
  const auto key = SigningKey::from_passphrase("fuzz");
  Verifier verifier{key, SigningPolicy::accept_unsigned, clock, 4};
  StreamParser parser;
  std::size_t at = 0;
  const std::size_t piece = size > 0 ? 1 + bytes[0] % 64 : 1;
  while (at < size) {
    const std::size_t n = std::min(piece, size - at);
    parser.push(bytes.subspan(at, n));
    at += n;
    while (auto f = parser.next()) exercise(*f, verifier);
  }
  parser.finish();
  while (auto f = parser.next()) exercise(*f, verifier);
  const auto& s = parser.stats();
  check(s.bytes == size);
  check(s.garbage_bytes <= size);
  check(parser.buffered() <= max_frame_len);
  return 0;
}
