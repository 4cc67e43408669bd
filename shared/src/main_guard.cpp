#include "skytrack/shared/main_guard.hpp"

#include <cxxabi.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <typeinfo>

namespace skytrack {
namespace {

// The name the terminate handler reports under (set once by guarded_main, before any thread).
std::string& program_name() {
  static std::string name = "skytrack";
  return name;
}

std::string demangle(const char* mangled) {
  int status = 0;
  const std::unique_ptr<char, decltype(&std::free)> plain{abi::__cxa_demangle(mangled, nullptr, nullptr, &status),
                                                          &std::free};
  return status == 0 && plain ? std::string{plain.get()} : std::string{mangled};
}

[[noreturn]] void on_terminate() {
  const std::string what = std::current_exception() ? describe_current_exception() : "std::terminate called";
  std::fprintf(stderr, "%s: fatal: %s\n", program_name().c_str(), what.c_str());
  std::fflush(stderr);
  std::_Exit(kExitUnexpected);
}

}  // namespace

std::string describe_current_exception() {
  const std::type_info* type = abi::__cxa_current_exception_type();
  if (type == nullptr) return "an unknown exception";
  const std::string name = demangle(type->name());
  try {
    throw;
  } catch (const std::exception& e) {
    return name + ": " + e.what();
  } catch (...) {
    return name;
  }
}

int guarded_main(std::string_view program, const std::function<int()>& body) {
  program_name() = std::string{program};
  std::set_terminate(on_terminate);
  try {
    return body();
  } catch (...) {
    const std::string what = describe_current_exception();
    std::fprintf(stderr, "%s: unexpected error: %s\n", program_name().c_str(), what.c_str());
    return kExitUnexpected;
  }
}

}  // namespace skytrack
