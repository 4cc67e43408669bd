// libFuzzer over what the uplink and downlink reassemble from untrusted bytes: the stream parser feeding
// the template receiver (BEGIN/CHUNK, its periodic poll, completion and verdict) and the frame reassembler.
// Time advances with the input so the timeouts and expiry paths run too.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "skytrack/protocol/parser.hpp"
#include "skytrack/transfer/frame_transfer.hpp"
#include "skytrack/transfer/template_upload.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // An exactly sized heap copy, so reads past the end are caught under any fuzzer.
  const std::vector<std::uint8_t> input(data, data + size);
  namespace msg = skytrack::protocol::msg;
  skytrack::protocol::StreamParser parser;
  skytrack::transfer::ReassemblerConfig frame_cfg;
  frame_cfg.max_frame_bytes = 64 * 1024;
  skytrack::transfer::FrameReassembler frames{frame_cfg};
  skytrack::transfer::ReceiverConfig rx_cfg;
  rx_cfg.max_bytes = 64 * 64 * 3;
  skytrack::transfer::TemplateReceiver templates{rx_cfg};
  skytrack::MonoTime now{};
  std::size_t offset = 0;
  while (offset < input.size()) {
    const std::size_t n = std::min<std::size_t>(1 + input[offset] % 64, input.size() - offset);
    parser.push(std::span{input.data() + offset, n});
    offset += n;
    now += std::chrono::milliseconds{input[offset - 1]} * 10;
    while (auto f = parser.next()) {
      if (auto c = f->as<msg::SkytrackFrameChunk>()) (void)frames.on_chunk(*c, now);
      if (auto b = f->as<msg::SkytrackTemplateBegin>()) (void)templates.on_begin(*b, f->sysid, f->compid, now);
      if (auto c = f->as<msg::SkytrackTemplateChunk>()) (void)templates.on_chunk(*c, now);
      if (auto done = templates.take_completed()) {
        const auto bpp = skytrack::transfer::bytes_per_pixel(static_cast<std::uint8_t>(done->format));
        if (!bpp || done->bytes.size() != std::size_t{done->width} * done->height * static_cast<std::size_t>(*bpp)) {
          __builtin_trap();  // the receiver must never hand out an inconsistent image
        }
        using Status = skytrack::protocol::SkytrackTransferStatus;
        (void)templates.finish(done->bytes.front() % 2 == 0 ? Status::COMPLETE
                                                            : Status::REJECTED_ZERO_VARIANCE);
      }
    }
    (void)templates.poll(now);
    frames.expire(now);
    if (frames.pending_bytes() > frame_cfg.max_pending_frames * frame_cfg.max_frame_bytes) __builtin_trap();
  }
  return 0;
}
