#pragma once
// What every program's main() runs its body through: an exception nobody expected (a library throwing
// at start-up, std::bad_alloc) is reported with its type and message and the program exits with
// kExitUnexpected instead of aborting. Also installed as the std::terminate handler, so an exception
// escaping another thread is reported the same way (then the process ends: nothing can be unwound).
//
//   int main(int argc, char** argv) {
//     return skytrack::guarded_main("skytrack-link", [&] { return run(argc, argv); });
//   }
//
//   skytrack-link: unexpected error: std::ios_base::failure[abi:cxx11]: basic_filebuf::underflow ...
#include <functional>
#include <string>
#include <string_view>

namespace skytrack {

inline constexpr int kExitUnexpected = 70;  // EX_SOFTWARE (sysexits.h): an internal error

// The demangled type and what() of the exception being handled ("std::bad_alloc: std::bad_alloc"),
// or "an unknown exception" outside a handler. Call only inside a catch block or a terminate handler.
[[nodiscard]] std::string describe_current_exception();

[[nodiscard]] int guarded_main(std::string_view program, const std::function<int()>& body);

}  // namespace skytrack
