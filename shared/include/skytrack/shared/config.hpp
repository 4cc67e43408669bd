#pragma once
// The one YAML configuration reader (library skytrack::config, which links yaml-cpp; the core
// skytrack::shared does not). Every config file of the project — payload, sim, gcs, missions, link —
// is read through it, so every error a user sees has one shape:
//
//   config/payload.yaml:12: telemetry.frames_hz: must be in [0, 30], got 80
//
// A loader walks the file through Node: read() leaves a field at its default when the key is absent and
// records an error naming file, line and dotted path when the value has the wrong type. Every key read
// or opened with child() is remembered, so finish() can refuse the keys nobody asked for (a misspelt key
// must not pass silently) without a second list of known keys. Then the struct's validate() (STYLE.md 8,
// skytrack/shared/validation.hpp) is run and its FieldErrors are mapped back to the lines they came from.
//
//   auto reader = skytrack::config::Reader::from_file(path);   // expected<Reader, ConfigError>
//   if (!reader) ... reader.error().to_string() ...
//   Node root = reader->root();
//   root.read("rate_bps", cfg.rate_bps);
//   root.child("loss").read("random_pct", cfg.loss.random_pct);
//   auto done = reader->finish(cfg);                            // expected<Config, ConfigErrors>
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <map>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "skytrack/shared/enum_names.hpp"
#include "skytrack/shared/expected.hpp"
#include "skytrack/shared/validation.hpp"

namespace skytrack::config {

struct ConfigError {
  std::string file;   // as given by the user
  int line = 0;       // 1-based; 0 when unknown (missing file, a command-line option)
  std::string field;  // dotted path; empty for whole-file errors
  std::string message;

  // "link.yaml:7: loss.random_pct: must be in [0, 100]"
  [[nodiscard]] std::string to_string() const;
};
using ConfigErrors = std::vector<ConfigError>;
[[nodiscard]] std::string to_string(const ConfigErrors& errors);  // one per line, each ending in '\n'
// FieldErrors not tied to a file (validate() after command-line options): "field: message" lines.
[[nodiscard]] ConfigErrors from_field_errors(const FieldErrors& errors, const std::string& origin);

class Reader;

// A view of one YAML node and its dotted path. Reading from an absent node does nothing.
class Node {
 public:
  [[nodiscard]] bool present() const { return node_.IsDefined() && !node_.IsNull(); }
  [[nodiscard]] bool has(std::string_view key) const;  // does not count as reading the key
  // The value under `key` (absent → a node that is not present); the key counts as known.
  [[nodiscard]] Node child(std::string_view key) const;
  [[nodiscard]] bool is_map() const { return present() && node_.IsMap(); }
  [[nodiscard]] bool is_sequence() const { return present() && node_.IsSequence(); }
  [[nodiscard]] bool is_scalar() const { return present() && node_.IsScalar(); }
  [[nodiscard]] std::size_t size() const { return is_sequence() ? node_.size() : 0; }
  [[nodiscard]] Node at(std::size_t index) const;  // sequence element, path "outages[2]"
  // Keys of a mapping in file order (for sections whose keys are names: parameters, buttons).
  [[nodiscard]] std::vector<std::string> keys() const;
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] int line() const;  // of the value; for an absent key, of the section it is missing from
  [[nodiscard]] std::string scalar() const { return is_scalar() ? node_.Scalar() : std::string{}; }

  // Sets `out` from the key when present (bool, integers, double, std::string, std::filesystem::path);
  // a wrong type or a value out of the integer's range records an error and leaves `out` alone.
  // Returns whether `out` was set.
  template <typename T>
  bool read(std::string_view key, T& out) const;
  // The same, and "missing" (at this node's line) when the key is absent.
  template <typename T>
  bool require(std::string_view key, T& out) const;
  // One of the named choices: "must be one of sim, faulhaber-serial, canopen, got 'stepper'". The choices
  // are the enum's table (skytrack/shared/enum_names.hpp) or, for a choice only the config has, a list.
  template <typename E, std::size_t N>
  bool read_choice(std::string_view key, E& out, const EnumNames<E, N>& choices) const {
    return read_choice_in(key, out, choices.data(), N);
  }
  template <typename E>
  bool read_choice(std::string_view key, E& out, std::initializer_list<EnumName<E>> choices) const {
    return read_choice_in(key, out, choices.begin(), choices.size());
  }
  // Reads this node itself as a scalar.
  template <typename T>
  bool read_self(T& out) const;
  // Records an error unless this node is absent or a mapping ("expected a mapping, got a list").
  bool expect_map() const;

  // Records an error at this node (its keys are then not refused one by one), or at `key` below it (at
  // this node's line when `key` is absent).
  void error(const std::string& message) const;
  void error(std::string_view key, const std::string& message) const;

 private:
  friend class Reader;
  Node(YAML::Node node, std::string path, Reader* reader, int line_hint = 0)
      : node_{std::move(node)}, path_{std::move(path)}, reader_{reader}, line_hint_{line_hint} {}
  [[nodiscard]] std::string key_path(std::string_view key) const;
  // The value under `key`, its key counted as asked for; `opened`: as a section whose keys are checked.
  [[nodiscard]] Node lookup(std::string_view key, bool opened) const;
  [[nodiscard]] bool read_text(std::string& text) const;
  [[nodiscard]] bool parse_integer(const std::string& text, long long& value) const;
  [[nodiscard]] bool parse_number(const std::string& text, double& value) const;
  template <typename E>
  bool read_choice_in(std::string_view key, E& out, const EnumName<E>* choices, std::size_t count) const;

  YAML::Node node_;
  std::string path_;
  Reader* reader_;
  int line_hint_ = 0;  // where an absent node's errors point: the line of the node it was looked up in
};

class Reader {
 public:
  // Refuses what is not a regular file, or larger than skytrack::kMaxTextFileBytes, by path and reason.
  [[nodiscard]] static expected<Reader, ConfigError> from_file(const std::filesystem::path& file);
  // `name` stands for the file in error messages.
  [[nodiscard]] static expected<Reader, ConfigError> from_string(const std::string& text, std::string name);

  [[nodiscard]] Node root() { return Node{root_, "", this}; }
  // Maps validate()'s FieldErrors (paths relative to `prefix`) to lines of this file.
  void add_field_errors(const FieldErrors& errors, const std::string& prefix = "");
  void add_error(const std::string& field, int line, const std::string& message);
  // Records every key in the file that no read(), require(), read_choice() or child() asked for, with
  // the keys that were asked for beside it. Sections read wholesale or refused for their type are skipped.
  void refuse_unread();
  // refuse_unread(), then config.validate() mapped to lines: the config when nothing was wrong.
  template <typename T>
  [[nodiscard]] expected<T, ConfigErrors> finish(T config, const std::string& prefix = "");

  [[nodiscard]] bool ok() const { return errors_.empty(); }
  // In file order (whole-file errors first).
  [[nodiscard]] const ConfigErrors& errors() const { return errors_; }
  [[nodiscard]] const std::string& file() const { return file_; }
  // The 1-based line of a dotted path ("a_to_b.outages[1].start_s"), or of its nearest present parent.
  [[nodiscard]] int line_of(const std::string& field) const;
  // True when that exact dotted path is in the file.
  [[nodiscard]] bool has(const std::string& field) const;

 private:
  friend class Node;
  Reader(YAML::Node root, std::string file) : root_{std::move(root)}, file_{std::move(file)} {}
  bool walk(const std::string& field, int& line) const;
  void mark(const std::string& parent, std::string_view key, bool opened);
  void refuse_unread_below(const YAML::Node& node, const std::string& path);

  YAML::Node root_;
  std::string file_;
  ConfigErrors errors_;
  std::map<std::string, std::set<std::string, std::less<>>, std::less<>> asked_;  // opened path → keys asked
};

// ------------------------------------------------------------------------------------------ templates

template <typename T>
bool Node::read(std::string_view key, T& out) const {
  const Node c = lookup(key, false);
  return c.present() && c.read_self(out);
}

template <typename T>
bool Node::require(std::string_view key, T& out) const {
  if (!has(key)) {
    (void)lookup(key, false);
    error(key, "missing");
    return false;
  }
  return read(key, out);
}

template <typename E>
bool Node::read_choice_in(std::string_view key, E& out, const EnumName<E>* choices, std::size_t count) const {
  std::string text;
  if (!read(key, text)) return false;
  std::string names;
  for (const auto& [name, value] : std::span{choices, count}) {
    if (name == text) {
      out = value;
      return true;
    }
    names += (names.empty() ? "" : ", ") + std::string{name};
  }
  error(key, "must be one of " + names + ", got '" + text + "'");
  return false;
}

template <typename T>
bool Node::read_self(T& out) const {
  std::string text;
  if (!present() || !read_text(text)) return false;
  if constexpr (std::is_same_v<T, std::string> || std::is_same_v<T, std::filesystem::path>) {
    out = T{text};
  } else if constexpr (std::is_same_v<T, bool>) {
    bool value = false;
    if (!YAML::convert<bool>::decode(node_, value)) {
      error("expected true or false, got '" + text + "'");
      return false;
    }
    out = value;
  } else if constexpr (std::is_integral_v<T>) {
    long long value = 0;
    if (!parse_integer(text, value)) return false;
    constexpr long double lo = static_cast<long double>(std::numeric_limits<T>::lowest());
    constexpr long double hi = static_cast<long double>(std::numeric_limits<T>::max());
    if ((std::is_unsigned_v<T> && value < 0) || static_cast<long double>(value) > hi ||
        static_cast<long double>(value) < lo) {
      error("value " + text + " out of range [" + std::to_string(std::numeric_limits<T>::lowest() + 0) + ", " +
            std::to_string(std::numeric_limits<T>::max() + 0) + "]");
      return false;
    }
    out = static_cast<T>(value);
  } else {
    static_assert(std::is_floating_point_v<T>, "Node::read supports bool, integers, floating point, strings, paths");
    double value = 0;
    if (!parse_number(text, value)) return false;
    out = static_cast<T>(value);
  }
  return true;
}

template <typename T>
expected<T, ConfigErrors> Reader::finish(T config, const std::string& prefix) {
  refuse_unread();
  add_field_errors(config.validate(), prefix);
  if (!ok()) return unexpected(errors_);
  return config;
}

}  // namespace skytrack::config
