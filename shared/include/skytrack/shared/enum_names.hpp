#pragma once
// An enum whose values have names a user types (a config choice, a command-line option) keeps them in
// one table, which serves its to_string, its parser and the config reader's read_choice alike, so the
// three cannot disagree:
//
//   inline constexpr EnumNames<Backend, 3> kBackendNames{{{"sim", Backend::sim}, ...}};
//   name_of(kBackendNames, b)                            // "sim"
//   value_of(kBackendNames, "sim")                       // std::optional<Backend>
//   node.read_choice("backend", g.backend, kBackendNames)
//
// Enums that are only ever printed (error codes) keep their exhaustive switch: -Wswitch checks that one.
#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace skytrack {

template <class E>
struct EnumName {
  std::string_view name;
  E value;
};
template <class E, std::size_t N>
using EnumNames = std::array<EnumName<E>, N>;

// The name of `value`, or `unknown` for a value the table does not hold (a cast from a bad integer).
template <class E, std::size_t N>
[[nodiscard]] constexpr std::string_view name_of(const EnumNames<E, N>& names, E value,
                                                 std::string_view unknown = "?") {
  for (const auto& n : names) {
    if (n.value == value) return n.name;
  }
  return unknown;
}

template <class E, std::size_t N>
[[nodiscard]] constexpr std::optional<E> value_of(const EnumNames<E, N>& names, std::string_view name) {
  for (const auto& n : names) {
    if (n.name == name) return n.value;
  }
  return std::nullopt;
}

}  // namespace skytrack
