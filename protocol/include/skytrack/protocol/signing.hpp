#pragma once
// MAVLink 2 message signing (mavlink-devguide guide/message_signing.md):
//   signature = SHA-256(key[32] + header[10, with magic] + payload + crc[2] + link_id + timestamp[6])[0:6]
//   timestamp = 48 bit, units of 10 us since 2015-01-01 00:00 UTC, strictly increasing per sent frame on a link.
// Receivers keep replay state per (sysid, compid, link_id); a stream they have not seen is refused when its
// timestamp is more than 60 s behind their local time; unsigned frames pass only by the link's policy.
#include <skytrack/protocol/frame.hpp>
#include <skytrack/shared/clock.hpp>
#include <skytrack/shared/expected.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string_view>

namespace skytrack::protocol {

inline constexpr std::uint64_t signing_epoch_unix_s = 1420070400;         // 2015-01-01T00:00:00Z
inline constexpr std::uint64_t signing_new_stream_limit = 60ULL * 100000;  // 60 s in 10 us units

// The signing timestamp for a wall-clock time (0 before 2015).
[[nodiscard]] std::uint64_t signing_timestamp(WallTime t);

enum class KeyError : std::uint8_t {
  not_found,              // no such file
  unreadable,             // exists but cannot be read
  not_a_file,             // a directory, FIFO or device
  bad_format,             // neither 64 hex digits nor 32 raw bytes
  insecure_permissions,   // readable or writable by group/others: chmod 600
  write_failed,           // cannot create/write the file
};
[[nodiscard]] std::string_view to_string(KeyError e);

// The 32-byte secret shared by both ends of a link. Never logged.
class SigningKey {
 public:
  SigningKey() = default;
  explicit SigningKey(const std::array<std::uint8_t, 32>& bytes) : bytes_{bytes} {}
  // SHA-256 of a passphrase: what MAVProxy, Mission Planner and node-mavlink derive.
  [[nodiscard]] static SigningKey from_passphrase(std::string_view passphrase);
  // A key file holds 64 hex digits (whitespace around ignored) or 32 raw bytes; it must be mode 0600 or
  // stricter. `save` writes hex, creating the file with mode 0600 (replacing any old file).
  [[nodiscard]] static expected<SigningKey, KeyError> load(const std::filesystem::path& path);
  [[nodiscard]] expected<void, KeyError> save(const std::filesystem::path& path) const;
  [[nodiscard]] const std::array<std::uint8_t, 32>& bytes() const { return bytes_; }
  friend bool operator==(const SigningKey&, const SigningKey&) = default;

 private:
  std::array<std::uint8_t, 32> bytes_{};
};

// The 6 signature bytes for a frame (`frame` = header with the signed flag set, payload, checksum).
[[nodiscard]] std::array<std::uint8_t, 6> compute_signature(const SigningKey& key,
                                                           std::span<const std::uint8_t> frame,
                                                           std::uint8_t link_id, std::uint64_t timestamp);

enum class SignerError : std::uint8_t { state_unreadable, state_not_a_file, state_corrupt, state_write_failed };
[[nodiscard]] std::string_view to_string(SignerError e);
// "FILE: signing state file cannot be written (its folder /x: No such file or directory)": the path, the
// error and, for a failed write, what stops it.
[[nodiscard]] std::string describe(SignerError e, const std::filesystem::path& file);

// Signs what one link sends. The last timestamp is kept in `state_file` (if given): written on creation (so
// a state that cannot be kept is refused at start-up, not lost at exit), at least once a minute of monotonic
// time while signing, by save_state(), and on destruction; on creation the first timestamp is
// max(clock, stored + 1), so a restart never reuses a timestamp.
class Signer {
 public:
  [[nodiscard]] static expected<Signer, SignerError> create(const SigningKey& key, std::uint8_t link_id,
                                                            const Clock& clock,
                                                            std::filesystem::path state_file = {});
  Signer(Signer&& other) noexcept;
  Signer& operator=(Signer&& other) noexcept;
  Signer(const Signer&) = delete;
  Signer& operator=(const Signer&) = delete;
  ~Signer();

  // The 13-byte signature block for `frame` (header with the signed flag, payload, checksum); uses the next
  // timestamp: max(clock, last + 1).
  [[nodiscard]] std::array<std::uint8_t, signature_len> sign(std::span<const std::uint8_t> frame);
  // A correctly signed incoming frame showed a later time: continue from there (never go back).
  void adopt_timestamp(std::uint64_t timestamp);
  [[nodiscard]] expected<void, SignerError> save_state();

  [[nodiscard]] std::uint8_t link_id() const { return link_id_; }
  [[nodiscard]] std::uint64_t last_timestamp() const { return last_; }
  [[nodiscard]] std::uint64_t failed_saves() const { return failed_saves_; }

 private:
  Signer(const SigningKey& key, std::uint8_t link_id, const Clock& clock, std::filesystem::path state_file,
         std::uint64_t last);
  SigningKey key_;
  std::uint8_t link_id_;
  const Clock* clock_;
  std::filesystem::path state_file_;  // empty: not persisted (or moved from)
  std::uint64_t last_;
  MonoTime last_save_;
  std::uint64_t failed_saves_ = 0;
};

// Per-link receive policy for unsigned frames (signed frames are always verified).
enum class SigningPolicy : std::uint8_t { require_signed, accept_unsigned };

enum class Rejection : std::uint8_t {
  unsigned_frame,      // not signed and the link requires signing
  bad_signature,       // signature does not match the key
  replay,              // timestamp not above the last one of its (sysid, compid, link_id) stream
  too_old,             // a new stream more than 60 s behind local time
  too_many_streams,    // the stream table is full
};
[[nodiscard]] std::string_view to_string(Rejection r);

struct VerifierStats {
  std::uint64_t accepted_signed = 0;
  std::uint64_t accepted_unsigned = 0;
  std::uint64_t unsigned_frame = 0;
  std::uint64_t bad_signature = 0;
  std::uint64_t replay = 0;
  std::uint64_t too_old = 0;
  std::uint64_t too_many_streams = 0;
  [[nodiscard]] std::uint64_t rejected() const {
    return unsigned_frame + bad_signature + replay + too_old + too_many_streams;
  }
};

// Checks what one link receives.
class Verifier {
 public:
  Verifier(const SigningKey& key, SigningPolicy policy, const Clock& clock, std::size_t max_streams = 64);

  // Accepts or rejects (and counts) one frame; accepted signed frames advance their stream's timestamp and
  // the local time, and are passed to the adopting signer, if any.
  [[nodiscard]] expected<void, Rejection> check(const Frame& frame);

  void set_policy(SigningPolicy policy) { policy_ = policy; }
  [[nodiscard]] SigningPolicy policy() const { return policy_; }
  // The signer of the same link, told about later timestamps seen (nullptr: none).
  void adopt_into(Signer* signer) { adopt_ = signer; }
  [[nodiscard]] const VerifierStats& stats() const { return stats_; }
  // max(clock, the largest timestamp accepted), in signing units.
  [[nodiscard]] std::uint64_t local_timestamp() const;
  [[nodiscard]] std::size_t stream_count() const { return streams_.size(); }

  // The replay state (each stream's last timestamp and the largest seen), kept across restarts: a receiver
  // that forgets it accepts, once, any frame captured less than 60 s before it restarted. One line per
  // stream, "sysid compid link_id timestamp", written atomically with mode 0600. load_state() of a missing
  // file loads nothing; a stream already known keeps the later of the two timestamps.
  [[nodiscard]] expected<void, SignerError> save_state(const std::filesystem::path& file) const;
  [[nodiscard]] expected<void, SignerError> load_state(const std::filesystem::path& file);

 private:
  SigningKey key_;
  SigningPolicy policy_;
  const Clock* clock_;
  std::size_t max_streams_;
  Signer* adopt_ = nullptr;
  std::uint64_t largest_seen_ = 0;
  std::map<std::uint32_t, std::uint64_t> streams_;  // (sysid << 16 | compid << 8 | link_id) -> last timestamp
  VerifierStats stats_;
};

}  // namespace skytrack::protocol
