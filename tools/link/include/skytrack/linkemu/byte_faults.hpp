#pragma once
// The serial radio's faults on single bytes (skytrack-link --framing bytes), pure and seeded:
//
//   for each byte:  Gilbert–Elliott state moves ─▶ lost (random_pct, or burst) ─▶ changed (corrupt_pct)
//                   ─▶ kept, then a random byte inserted after it (insert_pct)
//
// A lost run in the middle of a frame cuts it: its head arrives followed by whatever comes next (the
// next frame), which the receiver's parser must take apart again by resynchronising on the CRC. The
// burst model is the same as for units (fault_model.hpp), evaluated per byte: mean run 100 /
// bad_to_good_pct bytes.
#include <cstdint>
#include <span>
#include <vector>

#include "skytrack/linkemu/fault_model.hpp"

namespace skytrack::link::emu {

struct ByteFaultResult {
  std::vector<std::uint8_t> bytes;     // what goes on down the line
  std::uint64_t random_runs = 0;       // runs of bytes lost to random_pct
  std::uint64_t random_bytes = 0;
  std::uint64_t burst_runs = 0;        // runs of bytes lost to a burst
  std::uint64_t burst_bytes = 0;
  std::uint64_t corrupted = 0;         // bytes changed
  std::uint64_t inserted = 0;          // bytes added
  [[nodiscard]] bool damaged() const { return random_bytes + burst_bytes + corrupted + inserted > 0; }
};

// `burst_bad` is the Gilbert–Elliott state, carried from one call to the next (the line's fade goes on).
[[nodiscard]] ByteFaultResult apply_byte_faults(std::span<const std::uint8_t> in, const DirectionConfig& config,
                                                Dice& dice, bool& burst_bad);

}  // namespace skytrack::link::emu
