#include "skytrack/shared/config.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "skytrack/shared/file.hpp"

namespace skytrack::config {

std::string ConfigError::to_string() const {
  std::string text = file;
  if (line > 0) text += ":" + std::to_string(line);
  if (!text.empty()) text += ": ";
  if (!field.empty()) text += field + ": ";
  return text + message;
}

std::string to_string(const ConfigErrors& errors) {
  std::string text;
  for (const auto& e : errors) text += e.to_string() + "\n";
  return text;
}

ConfigErrors from_field_errors(const FieldErrors& errors, const std::string& origin) {
  ConfigErrors out;
  for (const auto& e : errors) out.push_back(ConfigError{origin, 0, e.field, e.message});
  return out;
}

namespace {

YAML::Node find_key(const YAML::Node& node, std::string_view key) {
  if (!node.IsMap()) return YAML::Node{YAML::NodeType::Undefined};
  for (const auto& kv : node) {
    if (kv.first.IsScalar() && kv.first.Scalar() == key) return kv.second;
  }
  return YAML::Node{YAML::NodeType::Undefined};
}

int line_of_mark(const YAML::Node& n) { return n.IsDefined() && n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

std::string kind_of(const YAML::Node& n) {
  if (n.IsMap()) return "a mapping";
  if (n.IsSequence()) return "a list";
  return "a value";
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
  const YAML::Node n = find_key(node_, key);
  return n.IsDefined() && !n.IsNull();
}

std::string Node::key_path(std::string_view key) const {
  return path_.empty() ? std::string{key} : path_ + "." + std::string{key};
}

Node Node::lookup(std::string_view key, bool opened) const {
  reader_->mark(path_, key, opened);
  return Node{find_key(node_, key), key_path(key), reader_, line()};
}

Node Node::child(std::string_view key) const { return lookup(key, true); }

Node Node::at(std::size_t index) const {
  const std::string path = path_ + "[" + std::to_string(index) + "]";
  reader_->asked_.try_emplace(path);
  return Node{is_sequence() && index < node_.size() ? node_[index] : YAML::Node{YAML::NodeType::Undefined}, path,
              reader_, line()};
}

std::vector<std::string> Node::keys() const {
  std::vector<std::string> out;
  if (!is_map()) return out;
  for (const auto& kv : node_) out.push_back(kv.first.IsScalar() ? kv.first.Scalar() : std::string{"?"});
  return out;
}

int Node::line() const {
  const int at = line_of_mark(node_);
  return at > 0 ? at : line_hint_;
}

bool Node::expect_map() const {
  if (!present() || node_.IsMap()) return true;
  error("expected a mapping, got " + kind_of(node_));
  return false;
}

bool Node::read_text(std::string& text) const {
  if (!node_.IsScalar()) {
    error("expected a value, got " + kind_of(node_));
    return false;
  }
  text = node_.Scalar();
  return true;
}

bool Node::parse_integer(const std::string& text, long long& value) const {
  // Decimal, or hexadecimal with 0x; never octal (YAML 1.2 reads 010 as ten, strtoll base 0 as eight).
  const bool hex = text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
  const char* begin = text.c_str() + (hex ? 2 : 0);
  char* end = nullptr;
  errno = 0;
  value = std::strtoll(begin, &end, hex ? 16 : 10);
  if (text.empty() || end == begin || *end != '\0' || errno == ERANGE) {
    error(errno == ERANGE ? "value " + text + " out of range" : "expected an integer, got '" + text + "'");
    return false;
  }
  return true;
}

bool Node::parse_number(const std::string& text, double& value) const {
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) {
    error("expected a number, got '" + text + "'");
    return false;
  }
  return true;
}

void Node::error(const std::string& message) const {
  // The value as a whole is wrong (a mapping where a list belongs): its keys are not refused one by one.
  reader_->asked_.erase(path_);
  reader_->add_error(path_, line(), message);
}

void Node::error(std::string_view key, const std::string& message) const {
  const Node c{find_key(node_, key), key_path(key), reader_, line()};
  reader_->add_error(c.path_, c.present() ? c.line() : line(), message);
}

expected<Reader, ConfigError> Reader::from_file(const std::filesystem::path& file) {
  auto text = read_file(file);
  if (!text) return unexpected(ConfigError{file.string(), 0, "", text.error().reason});
  return from_string(*text, file.string());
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
  const auto after = std::upper_bound(errors_.begin(), errors_.end(), line,
                                      [](int l, const ConfigError& e) { return l < e.line; });
  errors_.insert(after, ConfigError{file_, line, field, message});
}

void Reader::add_field_errors(const FieldErrors& errors, const std::string& prefix) {
  for (const auto& e : errors) {
    const std::string field = prefix.empty() ? e.field : e.field.empty() ? prefix : prefix + "." + e.field;
    add_error(field, line_of(field), e.message);
  }
}

void Reader::mark(const std::string& parent, std::string_view key, bool opened) {
  const std::string path = parent.empty() ? std::string{key} : parent + "." + std::string{key};
  asked_[parent].emplace(key);
  if (opened) asked_.try_emplace(path);
}

void Reader::refuse_unread() {
  asked_.try_emplace("");  // a loader that read nothing at the top still refuses what is there
  if (root_.IsMap()) refuse_unread_below(root_, "");
}

void Reader::refuse_unread_below(const YAML::Node& node, const std::string& path) {
  const auto asked = asked_.find(path);
  if (asked == asked_.end()) return;  // not read as a section: its type was refused, or it was taken whole
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) refuse_unread_below(node[i], path + "[" + std::to_string(i) + "]");
    return;
  }
  if (!node.IsMap()) return;
  for (const auto& kv : node) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string{"?"};
    const std::string below = path.empty() ? key : path + "." + key;
    if (asked->second.contains(key)) {
      refuse_unread_below(kv.second, below);
      continue;
    }
    std::string known;
    for (const auto& k : asked->second) known += (known.empty() ? "" : ", ") + k;
    add_error(below, line_of_mark(kv.first),
              known.empty() ? "unknown key (nothing is read here)" : "unknown key (known here: " + known + ")");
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
      char* end = nullptr;
      const unsigned long index = std::strtoul(field.c_str() + pos + 1, &end, 10);
      if (end != field.c_str() + close || !node.IsSequence() || index >= node.size()) return false;
      node.reset(node[index]);  // reset(): Node::operator= would overwrite the tree
      pos = close + 1;
    } else {
      const std::size_t end = std::min(field.find_first_of(".[", pos), field.size());
      node.reset(find_key(node, std::string_view{field}.substr(pos, end - pos)));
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
