#include "skytrack/shared/config.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

namespace skytrack::config {

std::string ConfigError::to_string() const {
  std::string text = file;
  if (line > 0) text += ":" + std::to_string(line);
  text += ": ";
  if (!field.empty()) text += field + ": ";
  return text + message;
}

std::string to_string(const std::vector<ConfigError>& errors) {
  std::string text;
  for (const auto& e : errors) text += e.to_string() + "\n";
  return text;
}

namespace {

YAML::Node lookup(const YAML::Node& node, std::string_view key) {
  if (!node.IsMap()) return YAML::Node{YAML::NodeType::Undefined};
  for (const auto& kv : node) {
    if (kv.first.IsScalar() && kv.first.Scalar() == key) return kv.second;
  }
  return YAML::Node{YAML::NodeType::Undefined};
}

expected<YAML::Node, ConfigError> parse(const std::string& text, const std::string& name) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return unexpected(ConfigError{name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "YAML syntax error: " + e.msg});
  }
}

}  // namespace

bool Node::has(std::string_view key) const {
  const YAML::Node n = lookup(node_, key);
  return n.IsDefined() && !n.IsNull();
}

std::string Node::key_path(std::string_view key) const {
  return path_.empty() ? std::string{key} : path_ + "." + std::string{key};
}

Node Node::child(std::string_view key) const { return Node{lookup(node_, key), key_path(key), reader_}; }

Node Node::at(std::size_t index) const {
  return Node{is_sequence() && index < node_.size() ? node_[index] : YAML::Node{YAML::NodeType::Undefined},
              path_ + "[" + std::to_string(index) + "]", reader_};
}

int Node::line() const { return node_.IsDefined() && node_.Mark().line >= 0 ? node_.Mark().line + 1 : 0; }

bool Node::read_scalar(const YAML::Node& n, const std::string& field, std::string& text) const {
  if (!n.IsScalar()) {
    reader_->add_error(field, line(), n.IsMap() ? "expected a value, got a mapping" : "expected a value, got a list");
    return false;
  }
  text = n.Scalar();
  return true;
}

void Node::allow_only(std::initializer_list<std::string_view> allowed) const {
  if (!present()) return;
  if (!node_.IsMap()) {
    error("expected a mapping");
    return;
  }
  for (const auto& kv : node_) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string{"?"};
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string known;
    for (const auto k : allowed) known += (known.empty() ? "" : ", ") + std::string{k};
    const int at = kv.first.Mark().line >= 0 ? kv.first.Mark().line + 1 : line();
    reader_->add_error(key_path(key), at, "unknown key (known here: " + known + ")");
  }
}

void Node::error(const std::string& message) const { reader_->add_error(path_, line(), message); }

void Node::error(std::string_view key, const std::string& message) const {
  const Node c = child(key);
  reader_->add_error(c.path_, c.present() ? c.line() : line(), message);
}

expected<Reader, ConfigError> Reader::from_file(const std::filesystem::path& file) {
  std::ifstream in{file, std::ios::binary};
  if (!in) return unexpected(ConfigError{file.string(), 0, "", "cannot open the file"});
  std::ostringstream text;
  text << in.rdbuf();
  return from_string(text.str(), file.string());
}

expected<Reader, ConfigError> Reader::from_string(const std::string& text, std::string name) {
  auto root = parse(text, name);
  if (!root) return unexpected(root.error());
  if (root->IsDefined() && !root->IsNull() && !root->IsMap()) {
    return unexpected(ConfigError{name, 1, "", "the top level must be a mapping of keys to values"});
  }
  return Reader{*root, std::move(name)};
}

void Reader::add_error(const std::string& field, int line, const std::string& message) {
  // A section read into two structs (skytrack-link's `link`) would report its errors twice.
  for (const auto& e : errors_) {
    if (e.field == field && e.line == line && e.message == message) return;
  }
  errors_.push_back(ConfigError{file_, line, field, message});
}

void Reader::add_field_errors(const FieldErrors& errors, const std::string& prefix) {
  for (const auto& e : errors) {
    const std::string field = prefix.empty() ? e.field : prefix + "." + e.field;
    add_error(field, line_of(field), e.message);
  }
}

bool Reader::walk(const std::string& field, int& line) const {
  // Tokens of "a.b[2].c": keys a, b, c and index 2.
  YAML::Node node;
  node.reset(root_);
  line = 0;
  std::size_t pos = 0;
  while (pos < field.size()) {
    if (field[pos] == '.') {
      ++pos;
      continue;
    }
    if (field[pos] == '[') {
      const std::size_t close = field.find(']', pos);
      if (close == std::string::npos) return false;
      std::size_t index = 0;
      try {
        index = static_cast<std::size_t>(std::stoul(field.substr(pos + 1, close - pos - 1)));
      } catch (const std::exception&) {
        return false;
      }
      if (!node.IsSequence() || index >= node.size()) return false;
      node.reset(node[index]);  // reset(): Node::operator= would overwrite the tree
      pos = close + 1;
    } else {
      const std::size_t end = std::min(field.find_first_of(".[", pos), field.size());
      node.reset(lookup(node, std::string_view{field}.substr(pos, end - pos)));
      pos = end;
    }
    if (!node.IsDefined()) return false;
    line = node.Mark().line + 1;
  }
  return true;
}

int Reader::line_of(const std::string& field) const {
  int line = 0;
  (void)walk(field, line);
  return line;
}

bool Reader::has(const std::string& field) const {
  int line = 0;
  return walk(field, line);
}

}  // namespace skytrack::config
