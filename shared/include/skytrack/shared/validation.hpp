#pragma once
// What every config struct's validate() returns (STYLE.md 8): one entry per bad field, named by its
// path in the YAML ("loss.random_pct"), so the loader can point at the file and line.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace skytrack {

struct FieldError {
  std::string field;    // dotted path, e.g. "a_to_b.loss.random_pct"
  std::string message;  // e.g. "must be in [0, 100]"
  friend bool operator==(const FieldError&, const FieldError&) = default;
};
using FieldErrors = std::vector<FieldError>;

// Prefixes every field of `inner` with `prefix.` and appends them to `out` (nested structs).
inline void append_prefixed(FieldErrors& out, const std::string& prefix, const FieldErrors& inner) {
  for (const auto& e : inner) out.push_back(FieldError{prefix.empty() ? e.field : prefix + "." + e.field, e.message});
}

// A number as a user writes it in a config file: 0.1, 3600, 1e+06 (printf's %g).
[[nodiscard]] inline std::string format_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

// The range check of the config structs' validate(): a value outside [lo, hi], or not a finite number,
// is {field, "must be in [lo, hi], got v"}.
inline void check_range(FieldErrors& out, const std::string& field, double value, double lo, double hi) {
  if (!std::isfinite(value) || value < lo || value > hi) {
    out.push_back({field, "must be in [" + format_number(lo) + ", " + format_number(hi) + "], got " + format_number(value)});
  }
}

// "field: message; field: message"
[[nodiscard]] inline std::string to_string(const FieldErrors& errors) {
  std::string text;
  for (const auto& e : errors) {
    if (!text.empty()) text += "; ";
    text += e.field + ": " + e.message;
  }
  return text;
}

}  // namespace skytrack
