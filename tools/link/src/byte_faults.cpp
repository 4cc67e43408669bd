#include "skytrack/linkemu/byte_faults.hpp"

namespace skytrack::link::emu {

ByteFaultResult apply_byte_faults(std::span<const std::uint8_t> in, const DirectionConfig& config, Dice& dice,
                                  bool& burst_bad) {
  ByteFaultResult r;
  r.bytes.reserve(in.size());
  const auto& burst = config.loss.burst;
  enum class Run { none, random, fade } run = Run::none;
  for (const std::uint8_t b : in) {
    // As for units: the burst state moves on every byte, lost or not, so the processes stay independent.
    bool burst_lost = false;
    if (burst.enabled()) {
      burst_bad = burst_bad ? !dice.chance(burst.bad_to_good_pct) : dice.chance(burst.good_to_bad_pct);
      burst_lost = dice.chance(burst_bad ? burst.loss_in_bad_pct : burst.loss_in_good_pct);
    }
    if (dice.chance(config.loss.random_pct)) {
      if (run != Run::random) ++r.random_runs;
      run = Run::random;
      ++r.random_bytes;
      continue;
    }
    if (burst_lost) {
      if (run != Run::fade) ++r.burst_runs;
      run = Run::fade;
      ++r.burst_bytes;
      continue;
    }
    run = Run::none;
    std::uint8_t out = b;
    if (dice.chance(config.corrupt_pct)) {
      out ^= static_cast<std::uint8_t>(1 + static_cast<unsigned>(dice.uniform() * 255.0));  // never 0: a change
      ++r.corrupted;
    }
    r.bytes.push_back(out);
    if (dice.chance(config.insert_pct)) {
      r.bytes.push_back(dice.byte());
      ++r.inserted;
    }
  }
  return r;
}

void Direction::admit_bytes(Chunk chunk, MonoTime now) {
  counters_.bytes_in += chunk.bytes.size();
  ++counters_.units_in;
  if (chunk.is_frame) ++counters_.frames_in;
  if (in_outage(now, now)) return drop(chunk, DropReason::outage);

  ByteFaultResult r = apply_byte_faults(chunk.bytes, config_, dice_, burst_bad_);
  const auto count = [this](DropReason reason, std::uint64_t runs, std::uint64_t bytes) {
    counters_.dropped_units[static_cast<std::size_t>(reason)] += runs;
    counters_.dropped_bytes[static_cast<std::size_t>(reason)] += bytes;
    counters_.lost_bytes += bytes;
  };
  count(DropReason::random_loss, r.random_runs, r.random_bytes);
  count(DropReason::burst_loss, r.burst_runs, r.burst_bytes);
  counters_.corrupted += r.corrupted;
  counters_.inserted += r.inserted;
  if (chunk.is_frame && r.damaged()) ++counters_.damaged_frames;
  if (r.bytes.empty()) return;
  // Only a frame that left untouched still counts as one on delivery.
  schedule(Chunk{std::move(r.bytes), chunk.is_frame && !r.damaged()}, now);
}

}  // namespace skytrack::link::emu
