#include <skytrack/protocol/signing.hpp>

#include <fcntl.h>
#include <openssl/crypto.h>
#include <openssl/sha.h>
#include <skytrack/shared/file.hpp>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <iterator>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace skytrack::protocol {

std::string_view to_string(KeyError e) {
  switch (e) {
    case KeyError::not_found: return "key file not found";
    case KeyError::unreadable: return "key file cannot be read";
    case KeyError::not_a_file: return "key file path is not a regular file (a directory, FIFO or device)";
    case KeyError::bad_format: return "key file must hold 64 hex digits or 32 raw bytes";
    case KeyError::insecure_permissions: return "key file is accessible by group or others (chmod 600 it)";
    case KeyError::write_failed: return "key file cannot be written";
  }
  return "unknown key error";
}

std::string_view to_string(SignerError e) {
  switch (e) {
    case SignerError::state_unreadable: return "signing state file cannot be read";
    case SignerError::state_not_a_file: return "signing state path is not a regular file (a directory, FIFO or device)";
    case SignerError::state_corrupt: return "signing state file does not hold a timestamp";
    case SignerError::state_write_failed: return "signing state file cannot be written";
  }
  return "unknown signer error";
}

std::string describe(SignerError e, const std::filesystem::path& file) {
  std::string text = file.string() + ": " + std::string{to_string(e)};
  if (e == SignerError::state_write_failed) {
    if (const std::string why = why_not_writable(file); !why.empty()) text += " (" + why + ")";
  }
  return text;
}

std::string_view to_string(Rejection r) {
  switch (r) {
    case Rejection::unsigned_frame: return "unsigned";
    case Rejection::bad_signature: return "bad_signature";
    case Rejection::replay: return "replay";
    case Rejection::too_old: return "too_old";
    case Rejection::too_many_streams: return "too_many_streams";
  }
  return "unknown";
}

std::uint64_t signing_timestamp(WallTime t) {
  const std::uint64_t unix_us = to_unix_us(t);
  const std::uint64_t epoch_us = signing_epoch_unix_s * 1000000ULL;
  return unix_us <= epoch_us ? 0 : (unix_us - epoch_us) / 10;
}

namespace {

// Writes `text` to `path` atomically (temporary file beside it, then rename) with the given mode.
bool write_file_atomically(const std::filesystem::path& path, std::string_view text, mode_t mode) {
  const std::string tmp = path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, mode);
  if (fd < 0) return false;
  bool ok = ::fchmod(fd, mode) == 0;
  std::size_t done = 0;
  while (ok && done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n <= 0) {
      ok = false;
    } else {
      done += static_cast<std::size_t>(n);
    }
  }
  ok = (::fsync(fd) == 0) && ok;
  ok = (::close(fd) == 0) && ok;
  if (ok) ok = ::rename(tmp.c_str(), path.c_str()) == 0;
  if (!ok) ::unlink(tmp.c_str());
  return ok;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

SigningKey SigningKey::from_passphrase(std::string_view passphrase) {
  std::array<std::uint8_t, 32> digest{};
  ::SHA256(reinterpret_cast<const unsigned char*>(passphrase.data()), passphrase.size(), digest.data());
  return SigningKey{digest};
}

expected<SigningKey, KeyError> SigningKey::load(const std::filesystem::path& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) return unexpected(KeyError::not_found);
  if (!std::filesystem::is_regular_file(st)) return unexpected(KeyError::not_a_file);
  using std::filesystem::perms;
  if ((st.permissions() & (perms::group_all | perms::others_all)) != perms::none) {
    return unexpected(KeyError::insecure_permissions);
  }
  // A key is 32 raw bytes or 64 hex digits with some whitespace: a larger file is not a key.
  const auto text = read_file(path, 4096);
  if (!text) return unexpected(text.error().reason.starts_with("is ") ? KeyError::bad_format : KeyError::unreadable);
  const std::string& content = *text;

  std::array<std::uint8_t, 32> bytes{};
  if (content.size() == bytes.size() &&
      !std::all_of(content.begin(), content.end(), [](char c) { return hex_value(c) >= 0; })) {
    std::copy(content.begin(), content.end(), bytes.begin());
    return SigningKey{bytes};
  }
  std::string hex;
  for (const char c : content) {
    if (std::isspace(static_cast<unsigned char>(c)) == 0) hex.push_back(c);
  }
  if (hex.size() != 64) return unexpected(KeyError::bad_format);
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    const int hi = hex_value(hex[2 * i]);
    const int lo = hex_value(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) return unexpected(KeyError::bad_format);
    bytes[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  return SigningKey{bytes};
}

expected<void, KeyError> SigningKey::save(const std::filesystem::path& path) const {
  static constexpr char digits[] = "0123456789abcdef";
  std::string hex;
  for (const auto b : bytes_) {
    hex.push_back(digits[b >> 4]);
    hex.push_back(digits[b & 0xF]);
  }
  hex.push_back('\n');
  if (!write_file_atomically(path, hex, 0600)) return unexpected(KeyError::write_failed);
  return {};
}

std::array<std::uint8_t, 6> compute_signature(const SigningKey& key, std::span<const std::uint8_t> frame,
                                             std::uint8_t link_id, std::uint64_t timestamp) {
  std::array<std::uint8_t, 32 + max_frame_len + 7> buf{};
  std::size_t n = 0;
  std::copy(key.bytes().begin(), key.bytes().end(), buf.begin());
  n += key.bytes().size();
  const std::size_t len = std::min(frame.size(), max_frame_len);
  std::copy_n(frame.begin(), len, buf.begin() + static_cast<std::ptrdiff_t>(n));
  n += len;
  buf[n++] = link_id;
  for (int i = 0; i < 6; ++i) buf[n++] = static_cast<std::uint8_t>((timestamp >> (8 * i)) & 0xFF);
  std::array<std::uint8_t, 32> digest{};
  ::SHA256(buf.data(), n, digest.data());
  OPENSSL_cleanse(buf.data(), key.bytes().size());
  std::array<std::uint8_t, 6> out{};
  std::copy_n(digest.begin(), out.size(), out.begin());
  return out;
}

// ---------------------------------------------------------------------------------------------- Signer

expected<Signer, SignerError> Signer::create(const SigningKey& key, std::uint8_t link_id, const Clock& clock,
                                             std::filesystem::path state_file) {
  std::uint64_t stored = 0;
  if (!state_file.empty()) {
    std::error_code ec;
    if (std::filesystem::exists(state_file, ec)) {
      if (!std::filesystem::is_regular_file(state_file, ec)) return unexpected(SignerError::state_not_a_file);
      const auto content = read_file(state_file, 256);  // one decimal number and a newline
      if (!content) return unexpected(SignerError::state_unreadable);
      const std::string text = content->substr(0, content->find('\n'));
      const auto [ptr, err] = std::from_chars(text.data(), text.data() + text.size(), stored);
      if (err != std::errc{} || text.empty()) return unexpected(SignerError::state_corrupt);
      (void)ptr;
    }
  }
  // The first sign() uses max(clock, stored + 1).
  Signer signer{key, link_id, clock, std::move(state_file), stored};
  if (auto saved = signer.save_state(); !saved) {
    signer.state_file_.clear();  // nothing to save on destruction either
    return unexpected(saved.error());
  }
  return signer;
}

Signer::Signer(const SigningKey& key, std::uint8_t link_id, const Clock& clock, std::filesystem::path state_file,
               std::uint64_t last)
    : key_{key}, link_id_{link_id}, clock_{&clock}, state_file_{std::move(state_file)}, last_{last},
      last_save_{clock.now()} {}

Signer::Signer(Signer&& other) noexcept
    : key_{other.key_}, link_id_{other.link_id_}, clock_{other.clock_},
      state_file_{std::exchange(other.state_file_, {})}, last_{other.last_}, last_save_{other.last_save_},
      failed_saves_{other.failed_saves_} {}

Signer& Signer::operator=(Signer&& other) noexcept {
  if (this != &other) {
    if (!state_file_.empty()) (void)save_state();
    key_ = other.key_;
    link_id_ = other.link_id_;
    clock_ = other.clock_;
    state_file_ = std::exchange(other.state_file_, {});
    last_ = other.last_;
    last_save_ = other.last_save_;
    failed_saves_ = other.failed_saves_;
  }
  return *this;
}

Signer::~Signer() {
  if (!state_file_.empty()) (void)save_state();
}

std::array<std::uint8_t, signature_len> Signer::sign(std::span<const std::uint8_t> frame) {
  last_ = std::max(signing_timestamp(clock_->wall_now()), last_ + 1);
  std::array<std::uint8_t, signature_len> block{};
  block[0] = link_id_;
  for (int i = 0; i < 6; ++i) block[1 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>((last_ >> (8 * i)) & 0xFF);
  const auto sig = compute_signature(key_, frame, link_id_, last_);
  std::copy(sig.begin(), sig.end(), block.begin() + 7);
  if (!state_file_.empty() && clock_->now() - last_save_ >= std::chrono::seconds{60}) {
    if (!save_state()) ++failed_saves_;
  }
  return block;
}

void Signer::adopt_timestamp(std::uint64_t timestamp) { last_ = std::max(last_, timestamp); }

expected<void, SignerError> Signer::save_state() {
  if (state_file_.empty()) return {};
  last_save_ = clock_->now();
  if (!write_file_atomically(state_file_, std::to_string(last_) + "\n", 0600)) {
    return unexpected(SignerError::state_write_failed);
  }
  return {};
}

// -------------------------------------------------------------------------------------------- Verifier

Verifier::Verifier(const SigningKey& key, SigningPolicy policy, const Clock& clock, std::size_t max_streams)
    : key_{key}, policy_{policy}, clock_{&clock}, max_streams_{max_streams} {}

std::uint64_t Verifier::local_timestamp() const {
  return std::max(signing_timestamp(clock_->wall_now()), largest_seen_);
}

expected<void, SignerError> Verifier::save_state(const std::filesystem::path& file) const {
  std::string text;
  for (const auto& [key, timestamp] : streams_) {
    text += std::to_string(key >> 16) + " " + std::to_string((key >> 8) & 0xFF) + " " + std::to_string(key & 0xFF) +
            " " + std::to_string(timestamp) + "\n";
  }
  if (!write_file_atomically(file, text, 0600)) return unexpected(SignerError::state_write_failed);
  return {};
}

expected<void, SignerError> Verifier::load_state(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return {};
  if (!std::filesystem::is_regular_file(file, ec)) return unexpected(SignerError::state_not_a_file);
  const auto content = read_file(file);
  if (!content) return unexpected(SignerError::state_unreadable);
  std::istringstream in{*content};
  std::map<std::uint32_t, std::uint64_t> loaded;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::array<std::uint64_t, 4> v{};
    const char* p = line.data();
    const char* const end = line.data() + line.size();
    for (std::size_t i = 0; i < v.size(); ++i) {
      while (p < end && *p == ' ') ++p;
      const auto [next, err] = std::from_chars(p, end, v[i]);
      if (err != std::errc{}) return unexpected(SignerError::state_corrupt);
      p = next;
    }
    if (p != end || v[0] > 255 || v[1] > 255 || v[2] > 255 || v[3] >= (1ULL << 48)) {
      return unexpected(SignerError::state_corrupt);
    }
    loaded[static_cast<std::uint32_t>((v[0] << 16) | (v[1] << 8) | v[2])] = v[3];
  }
  for (const auto& [key, timestamp] : loaded) {
    auto it = streams_.find(key);
    if (it == streams_.end()) {
      if (streams_.size() >= max_streams_) continue;
      streams_.emplace(key, timestamp);
    } else {
      it->second = std::max(it->second, timestamp);
    }
    largest_seen_ = std::max(largest_seen_, timestamp);
  }
  return {};
}

expected<void, Rejection> Verifier::check(const Frame& frame) {
  if (!frame.is_signed()) {
    if (policy_ == SigningPolicy::accept_unsigned) {
      ++stats_.accepted_unsigned;
      return {};
    }
    ++stats_.unsigned_frame;
    return unexpected(Rejection::unsigned_frame);
  }
  const SignatureBlock& s = *frame.signature;
  const auto expected_sig = compute_signature(key_, frame.signed_part(), s.link_id, s.timestamp);
  if (CRYPTO_memcmp(expected_sig.data(), s.signature.data(), expected_sig.size()) != 0) {
    ++stats_.bad_signature;
    return unexpected(Rejection::bad_signature);
  }
  const std::uint32_t key = (static_cast<std::uint32_t>(frame.sysid) << 16) |
                            (static_cast<std::uint32_t>(frame.compid) << 8) | s.link_id;
  const auto it = streams_.find(key);
  if (it != streams_.end()) {
    if (s.timestamp <= it->second) {
      ++stats_.replay;
      return unexpected(Rejection::replay);
    }
    it->second = s.timestamp;
  } else {
    if (s.timestamp + signing_new_stream_limit < local_timestamp()) {
      ++stats_.too_old;
      return unexpected(Rejection::too_old);
    }
    if (streams_.size() >= max_streams_) {
      ++stats_.too_many_streams;
      return unexpected(Rejection::too_many_streams);
    }
    streams_.emplace(key, s.timestamp);
  }
  if (s.timestamp > largest_seen_) {
    largest_seen_ = s.timestamp;
    if (adopt_ != nullptr) adopt_->adopt_timestamp(s.timestamp);
  }
  ++stats_.accepted_signed;
  return {};
}

}  // namespace skytrack::protocol
