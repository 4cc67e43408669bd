#pragma once
// skytrack::expected / skytrack::unexpected: std::expected where the compiler has it (g++ 12, C++23),
// tl::expected otherwise (clang-14, which builds the libFuzzer targets, cannot compile libstdc++'s
// <expected>). Use only the common subset: has_value(), operator bool, *, ->, value(), error(),
// and `return skytrack::unexpected(err);`.
#include <version>
#if defined(__cpp_lib_expected)
#include <expected>
namespace skytrack {
using std::expected;
using std::unexpected;
}  // namespace skytrack
#else
#include <tl/expected.hpp>
namespace skytrack {
using tl::expected;
using tl::unexpected;
}  // namespace skytrack
#endif
