#pragma once
// A strict walk over one YAML map for the config loaders: each key read is marked, the rest are
// reported as unknown; wrong types become problems naming the dotted field and its line.
#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

#include <skytrack/payload/config.hpp>

#include <sstream>

namespace skytrack::payload {

// Walks one YAML map: each key read is marked, the rest are reported as unknown.
class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string prefix, std::vector<ConfigProblem>& problems)
      : node_{node}, prefix_{std::move(prefix)}, problems_{problems} {
    if (node_ && !node_.IsNull() && !node_.IsMap()) {
      problems_.push_back({prefix_.empty() ? "(top level)" : prefix_.substr(0, prefix_.size() - 1),
                           "must be a map of keys", line(node_)});
      valid_ = false;
    }
  }
  ~MapReader() {
    if (!valid_ || !node_ || !node_.IsMap()) return;
    for (const auto& kv : node_) {
      const auto key = kv.first.as<std::string>("");
      if (!seen_.contains(key)) {
        problems_.push_back({prefix_ + key, "unknown key", line(kv.first)});
      }
    }
  }
  MapReader(const MapReader&) = delete;
  MapReader& operator=(const MapReader&) = delete;

  template <typename T>
  void read(const std::string& key, T& into, const char* type_name) {
    seen_.insert(key);
    if (!valid_) return;
    const YAML::Node v = node_[key];
    if (!v) return;
    try {
      into = v.as<T>();
    } catch (const YAML::Exception&) {
      problems_.push_back({prefix_ + key, std::string{"must be "} + type_name, line(v)});
    }
  }
  void read_int(const std::string& key, int& into) { read(key, into, "an integer"); }
  void read_double(const std::string& key, double& into) { read(key, into, "a number"); }
  void read_bool(const std::string& key, bool& into) { read(key, into, "true or false"); }
  void read_string(const std::string& key, std::string& into) {
    seen_.insert(key);
    if (!valid_) return;
    const YAML::Node v = node_[key];
    if (!v) return;
    if (!v.IsScalar()) {
      problems_.push_back({prefix_ + key, "must be a string", line(v)});
      return;
    }
    into = v.as<std::string>();
  }
  // A sub-section kept as YAML text for the library that owns it.
  void read_raw(const std::string& key, std::string& into) {
    seen_.insert(key);
    if (!valid_) return;
    const YAML::Node v = node_[key];
    if (!v || v.IsNull()) return;
    if (!v.IsMap()) {
      problems_.push_back({prefix_ + key, "must be a map of keys", line(v)});
      return;
    }
    YAML::Emitter e;
    e << v;
    into = e.c_str();
  }
  [[nodiscard]] YAML::Node child(const std::string& key) {
    seen_.insert(key);
    return valid_ ? node_[key] : YAML::Node{};
  }
  [[nodiscard]] std::string prefix() const { return prefix_; }
  [[nodiscard]] int line_of(const std::string& key) const {
    return valid_ && node_[key] ? line(node_[key]) : 0;
  }

  // Every key of the map, in file order (for sections whose keys are names, e.g. parameters).
  [[nodiscard]] std::vector<std::string> keys() const {
    std::vector<std::string> out;
    if (!valid_ || !node_ || !node_.IsMap()) return out;
    for (const auto& kv : node_) out.push_back(kv.first.as<std::string>(""));
    return out;
  }
  void problem(const std::string& key, std::string message) {
    problems_.push_back({prefix_ + key, std::move(message), line_of(key)});
  }
  static int line(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

 private:
  YAML::Node node_;
  std::string prefix_;
  std::vector<ConfigProblem>& problems_;
  std::set<std::string> seen_;
  bool valid_ = true;
};

}  // namespace skytrack::payload
