#pragma once
// YAML configuration loading (library skytrack::config, which links yaml-cpp; the core skytrack::shared
// does not). A loader reads a file into plain config structs through Node::read(), which leaves a
// field at its default when the key is absent and records an error naming file, line and field path
// when the value has the wrong type; allow_only() catches misspelt keys. Then the struct's validate()
// (STYLE.md 8) is run and its FieldErrors are mapped back to the lines they came from:
//
//   link.yaml:7: loss.random_pct: must be in [0, 100]
//
//   auto reader = skytrack::config::Reader::from_file(path);     // expected<Reader, ConfigError>
//   Node root = reader->root();
//   root.allow_only({"rate_bps", "loss"});
//   root.read("rate_bps", cfg.rate_bps);
//   root.child("loss").read("random_pct", cfg.loss.random_pct);
//   reader->add_field_errors(cfg.validate());
//   if (!reader->ok()) ... reader->errors() ...
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <exception>
#include <initializer_list>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "skytrack/shared/expected.hpp"
#include "skytrack/shared/validation.hpp"

namespace skytrack::config {

struct ConfigError {
  std::string file;   // as given by the user
  int line = 0;       // 1-based; 0 when unknown (missing file)
  std::string field;  // dotted path; empty for whole-file errors
  std::string message;

  // "link.yaml:7: loss.random_pct: must be in [0, 100]"
  [[nodiscard]] std::string to_string() const;
};
[[nodiscard]] std::string to_string(const std::vector<ConfigError>& errors);  // one per line

class Reader;

// A view of one YAML node and its dotted path. Reading from an absent node does nothing.
class Node {
 public:
  [[nodiscard]] bool present() const { return node_.IsDefined() && !node_.IsNull(); }
  [[nodiscard]] bool has(std::string_view key) const;
  [[nodiscard]] Node child(std::string_view key) const;
  [[nodiscard]] bool is_sequence() const { return present() && node_.IsSequence(); }
  [[nodiscard]] std::size_t size() const { return is_sequence() ? node_.size() : 0; }
  [[nodiscard]] Node at(std::size_t index) const;  // sequence element, path "outages[2]"
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] int line() const;

  // Sets `out` from the key when present (bool, integers, double, std::string); a wrong type or a
  // value out of the integer's range records an error and leaves `out` alone.
  template <typename T>
  void read(std::string_view key, T& out) const;
  // Reads this node itself as a scalar.
  template <typename T>
  void read_self(T& out) const;

  // Records an error for every key of this mapping not in `allowed` (a typo must not pass silently).
  void allow_only(std::initializer_list<std::string_view> allowed) const;
  // Records an error at this node (or at `key` below it).
  void error(const std::string& message) const;
  void error(std::string_view key, const std::string& message) const;
  [[nodiscard]] const YAML::Node& yaml() const { return node_; }

 private:
  friend class Reader;
  Node(YAML::Node node, std::string path, Reader* reader)
      : node_{std::move(node)}, path_{std::move(path)}, reader_{reader} {}
  [[nodiscard]] std::string key_path(std::string_view key) const;
  bool read_scalar(const YAML::Node& n, const std::string& field, std::string& text) const;

  YAML::Node node_;
  std::string path_;
  Reader* reader_;
};

class Reader {
 public:
  [[nodiscard]] static expected<Reader, ConfigError> from_file(const std::filesystem::path& file);
  // `name` stands for the file in error messages.
  [[nodiscard]] static expected<Reader, ConfigError> from_string(const std::string& text, std::string name);

  [[nodiscard]] Node root() { return Node{root_, "", this}; }
  // Maps validate()'s FieldErrors (paths relative to `prefix`) to lines of this file.
  void add_field_errors(const FieldErrors& errors, const std::string& prefix = "");
  void add_error(const std::string& field, int line, const std::string& message);
  [[nodiscard]] bool ok() const { return errors_.empty(); }
  [[nodiscard]] const std::vector<ConfigError>& errors() const { return errors_; }
  [[nodiscard]] const std::string& file() const { return file_; }
  // The 1-based line of a dotted path ("a_to_b.outages[1].start_s"), or of its nearest present parent.
  [[nodiscard]] int line_of(const std::string& field) const;
  // True when that exact dotted path is in the file.
  [[nodiscard]] bool has(const std::string& field) const;

 private:
  Reader(YAML::Node root, std::string file) : root_{std::move(root)}, file_{std::move(file)} {}
  bool walk(const std::string& field, int& line) const;
  YAML::Node root_;
  std::string file_;
  std::vector<ConfigError> errors_;
};

template <typename T>
void Node::read(std::string_view key, T& out) const {
  if (!has(key)) return;
  child(key).read_self(out);
}

template <typename T>
void Node::read_self(T& out) const {
  if (!present()) return;
  std::string text;
  if (!read_scalar(node_, path_, text)) return;
  if constexpr (std::is_same_v<T, std::string>) {
    out = text;
  } else if constexpr (std::is_same_v<T, bool>) {
    bool value = false;
    if (YAML::convert<bool>::decode(node_, value)) {
      out = value;
    } else {
      error("expected true or false, got '" + text + "'");
    }
  } else if constexpr (std::is_integral_v<T>) {
    long long value = 0;
    std::size_t used = 0;
    bool parsed = false;
    try {
      value = std::stoll(text, &used, 0);
      parsed = used == text.size();
    } catch (const std::exception&) {
      parsed = false;
    }
    if (!parsed) {
      error("expected an integer, got '" + text + "'");
    } else if ((std::is_unsigned_v<T> && value < 0) ||
               static_cast<long double>(value) > static_cast<long double>(std::numeric_limits<T>::max()) ||
               static_cast<long double>(value) < static_cast<long double>(std::numeric_limits<T>::lowest())) {
      error("value " + text + " out of range for this field");
    } else {
      out = static_cast<T>(value);
    }
  } else {
    static_assert(std::is_floating_point_v<T>, "Node::read supports bool, integers, floating point, std::string");
    double value = 0;
    std::size_t used = 0;
    bool parsed = false;
    try {
      value = std::stod(text, &used);
      parsed = used == text.size();
    } catch (const std::exception&) {
      parsed = false;
    }
    if (parsed) {
      out = static_cast<T>(value);
    } else {
      error("expected a number, got '" + text + "'");
    }
  }
}

}  // namespace skytrack::config
