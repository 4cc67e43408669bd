#pragma once
// Little-endian field access for MAVLink payloads (all MAVLink fields are little-endian), used by the
// generated messages, plus helpers for the char[N] string fields.
#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string_view>
#include <type_traits>

namespace skytrack::protocol::wire {

static_assert(std::endian::native == std::endian::little,
              "the wire helpers copy fields as they lie in memory; add byte swapping for big-endian hosts");

template <class T>
  requires std::is_arithmetic_v<T>
inline void put(std::uint8_t* out, T value) {
  std::memcpy(out, &value, sizeof value);
}

template <class T>
  requires std::is_arithmetic_v<T>
inline void get(const std::uint8_t* in, T& value) {
  std::memcpy(&value, in, sizeof value);
}

template <class T, std::size_t N>
inline void put_array(std::uint8_t* out, const std::array<T, N>& values) {
  std::memcpy(out, values.data(), sizeof(T) * N);
}

template <class T, std::size_t N>
inline void get_array(const std::uint8_t* in, std::array<T, N>& values) {
  std::memcpy(values.data(), in, sizeof(T) * N);
}

// A copy of `payload` extended with zeros (or cut) to N bytes: MAVLink 2 receivers zero-fill truncated payloads.
template <std::size_t N>
[[nodiscard]] inline std::array<std::uint8_t, N> zero_filled(std::span<const std::uint8_t> payload) {
  std::array<std::uint8_t, N> out{};
  std::copy_n(payload.begin(), std::min(N, payload.size()), out.begin());
  return out;
}

// The text of a char[N] field: up to the first NUL, or all N chars (MAVLink omits the NUL when full).
template <std::size_t N>
[[nodiscard]] inline std::string_view text(const std::array<char, N>& field) {
  const auto* end = std::find(field.begin(), field.end(), '\0');
  return {field.data(), static_cast<std::size_t>(end - field.begin())};
}

// Sets a char[N] field: the text, cut to N chars, NUL-padded.
template <std::size_t N>
inline void set_text(std::array<char, N>& field, std::string_view value) {
  field.fill('\0');
  std::copy_n(value.begin(), std::min(N, value.size()), field.begin());
}

}  // namespace skytrack::protocol::wire
