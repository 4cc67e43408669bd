#pragma once
// One direction of the emulated pass-through: pure logic, time passed in, seeded (STYLE.md 3, 14).
//
//   input bytes ─▶ units (whole MAVLink frames, or whole reads/datagrams) ─▶ outage? ─▶ loss
//   (random, Gilbert–Elliott burst) ─▶ corruption ─▶ duplication ─▶ reordering ─▶ bounded queue
//   ─▶ serialisation at rate_bps (bits_per_byte per byte, as a UART) ─▶ latency + jitter
//   ─▶ polling cadence ─▶ writes of at most mtu_bytes
//
// Framing::bytes is the serial radio: loss (random and burst), corruption and insertion act on single
// bytes (byte_faults.hpp), so a frame arrives cut in the middle, glued to the next one, or with garbage
// inside; the receiver's parser has to resynchronise. A serial line neither duplicates nor reorders, so
// those faults are refused in that mode (EmulatorConfig::validate). The other framings keep whole units:
// a packet radio loses whole packets.
//
// Outages are windows [start_s, end_s) in seconds since the emulator started: a unit is lost if it
// arrives in one, or if its transmission on the emulated link overlaps one. Jitter never reorders
// (a serial line keeps order); only reorder_pct does.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "skytrack/linkemu/frame_scanner.hpp"
#include "skytrack/shared/clock.hpp"
#include "skytrack/shared/enum_names.hpp"
#include "skytrack/shared/validation.hpp"

namespace skytrack::link::emu {

struct Outage {
  double start_s = 0.0;  // since start, inclusive
  double end_s = 0.0;    // exclusive
  friend bool operator==(const Outage&, const Outage&) = default;
};

// Gilbert–Elliott two-state burst loss, evaluated once per unit (per byte with framing bytes). Off while
// good_to_bad_pct is 0.
//
//        good_to_bad_pct
//   GOOD ───────────────▶ BAD        a unit is lost with loss_in_good_pct in GOOD,
//   ◀─────────────────── (burst)     loss_in_bad_pct in BAD; the state moves first
//        bad_to_good_pct
struct BurstLossConfig {
  double good_to_bad_pct = 0.0;   // chance per unit of entering the bad state
  double bad_to_good_pct = 25.0;  // chance per unit of leaving it (mean burst = 100 / this units)
  double loss_in_bad_pct = 100.0;
  double loss_in_good_pct = 0.0;
  [[nodiscard]] bool enabled() const { return good_to_bad_pct > 0.0; }
  [[nodiscard]] FieldErrors validate() const;
};

struct LossConfig {
  double random_pct = 0.0;  // independent loss per unit (framing bytes: per byte)
  BurstLossConfig burst;
  [[nodiscard]] FieldErrors validate() const;
};

struct DirectionConfig {
  double rate_bps = 0.0;            // emulated line rate; 0 = unlimited
  std::uint32_t bits_per_byte = 10;  // 10 = UART 8N1 (start + 8 + stop)
  double latency_ms = 0.0;          // fixed delay after serialisation
  double jitter_ms = 0.0;           // extra delay, uniform in [0, jitter_ms]
  LossConfig loss;
  double duplicate_pct = 0.0;  // chance a unit is delivered twice
  double reorder_pct = 0.0;    // chance a unit is held back and delivered after the next one
  double reorder_max_hold_ms = 200.0;  // a held unit goes anyway after this long
  double corrupt_pct = 0.0;    // chance one byte of a unit is changed (framing bytes: each byte)
  double insert_pct = 0.0;     // framing bytes only: chance a random byte is inserted after each byte
  std::vector<Outage> outages;
  std::size_t mtu_bytes = 0;         // most bytes per write out; 0 = one unit per write
  double poll_interval_ms = 0.0;     // deliver only at poll ticks (the Piccolo ground station polls)
  std::size_t queue_limit_bytes = 65536;  // bytes inside the link; a unit beyond that is dropped

  [[nodiscard]] FieldErrors validate() const;
  // True when every fault is off and there is no rate, latency or polling: a plain bridge.
  [[nodiscard]] bool transparent() const;
};

// automatic: MAVLink frames where found, else per read; raw: per read/datagram; bytes: a serial line,
// faults per byte (frames found only to count the damaged ones).
enum class Framing { automatic, raw, bytes };
inline constexpr EnumNames<Framing, 3> kFramingNames{
    {{"auto", Framing::automatic}, {"raw", Framing::raw}, {"bytes", Framing::bytes}}};
[[nodiscard]] const char* to_string(Framing f);

// The emulator's random source: one seeded generator per direction, so a seed replays a run.
class Dice {
 public:
  explicit Dice(std::uint64_t seed) : rng_{seed} {}
  [[nodiscard]] double uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }  // [0, 1)
  [[nodiscard]] bool chance(double pct) { return pct > 0.0 && uniform() * 100.0 < pct; }
  [[nodiscard]] std::uint8_t byte() { return static_cast<std::uint8_t>(rng_() >> 56); }

 private:
  std::mt19937_64 rng_;
};

enum class DropReason : std::uint8_t { outage, random_loss, burst_loss, queue_full, output_blocked, no_peer, write_error };
inline constexpr std::size_t kDropReasonCount = 7;
[[nodiscard]] const char* to_string(DropReason r);

// With framing bytes a unit is what one read brought (one frame or a run between frames); dropped_*
// for random_loss and burst_loss count runs of lost bytes (dropped_bytes their bytes), corrupted counts
// bytes changed, and frames_delivered only frames that left without a fault in them.
struct DirectionCounters {
  std::uint64_t bytes_in = 0;
  std::uint64_t units_in = 0;   // frames + raw chunks
  std::uint64_t frames_in = 0;  // MAVLink frames recognised
  std::uint64_t bytes_delivered = 0;
  std::uint64_t units_delivered = 0;
  std::uint64_t frames_delivered = 0;
  std::uint64_t dropped_units[kDropReasonCount] = {};
  std::uint64_t dropped_bytes[kDropReasonCount] = {};
  std::uint64_t duplicated = 0;
  std::uint64_t reordered = 0;
  std::uint64_t corrupted = 0;
  std::uint64_t inserted = 0;        // bytes added (framing bytes)
  std::uint64_t lost_bytes = 0;      // all reasons
  std::uint64_t damaged_frames = 0;  // framing bytes: frames with a byte lost, changed or added
  std::uint64_t queued_units = 0;  // inside the link now
  std::uint64_t queued_bytes = 0;
  std::uint64_t queue_high_water_bytes = 0;  // includes the unit on the line and those in their latency
  std::uint64_t line_wait_max_us = 0;  // longest a unit waited for the line (rate_bps) before its first bit

  [[nodiscard]] std::uint64_t dropped_total() const;
  // "bytes_in=... frames_in=... delivered_bytes=... dropped_outage=... ... queued_bytes=..."
  [[nodiscard]] std::string to_string() const;
};

// Bytes to write to the output now, and what they stand for (for the counters).
struct Delivery {
  std::vector<std::uint8_t> bytes;
  std::uint64_t units = 0;
  std::uint64_t frames = 0;
};

class Direction {
 public:
  Direction(const DirectionConfig& config, Framing framing, std::uint64_t seed, MonoTime start);

  // Bytes read from the input side. `datagram`: one whole datagram (no frame spans two of them).
  void input(std::span<const std::uint8_t> bytes, bool datagram, MonoTime now);
  // Releases held bytes and held-back units whose time has come.
  void advance(MonoTime now);
  // Everything due for the output at `now`, grouped into writes.
  [[nodiscard]] std::vector<Delivery> take_due(MonoTime now);
  // The output accepted `d`, or dropped it for `reason`.
  void delivered(const Delivery& d);
  void output_dropped(const Delivery& d, DropReason reason);
  // When advance()/take_due() next have work; nullopt when idle.
  [[nodiscard]] std::optional<MonoTime> next_event() const;

  // A partial frame held longer than this goes out as raw bytes (a quiet line).
  void set_frame_timeout(std::chrono::nanoseconds timeout) { frame_timeout_ = timeout; }
  [[nodiscard]] const DirectionCounters& counters() const { return counters_; }
  [[nodiscard]] const DirectionConfig& config() const { return config_; }

 private:
  struct InFlight {
    std::vector<std::uint8_t> bytes;
    bool is_frame = false;
    MonoTime due;
  };
  struct Held {
    Chunk chunk;
    MonoTime release;
  };

  void admit(Chunk chunk, MonoTime now);
  void admit_bytes(Chunk chunk, MonoTime now);
  void schedule(Chunk chunk, MonoTime now);
  void drop(const Chunk& chunk, DropReason reason);
  [[nodiscard]] bool in_outage(MonoTime from, MonoTime to) const;
  [[nodiscard]] MonoTime after_start(double seconds) const;

  DirectionConfig config_;
  Framing framing_;
  MonoTime start_;
  Dice dice_;
  FrameScanner scanner_;
  std::chrono::nanoseconds frame_timeout_{std::chrono::milliseconds{250}};
  MonoTime held_since_{};
  bool burst_bad_ = false;
  std::optional<Held> reorder_held_;
  MonoTime link_free_at_{};
  MonoTime last_due_{};
  std::deque<InFlight> in_flight_;
  DirectionCounters counters_;
};

}  // namespace skytrack::link::emu
