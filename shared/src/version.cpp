#include "skytrack/shared/version.hpp"

#ifndef SKYTRACK_VERSION
#define SKYTRACK_VERSION "unknown"
#endif

namespace skytrack {
std::string_view version_string() { return "skytrack " SKYTRACK_VERSION; }
}  // namespace skytrack
