#include <skytrack/payload/param_table.hpp>

#include <cmath>

namespace skytrack::payload {

bool is_integer(protocol::MavParamType t) { return t != protocol::MavParamType::REAL32; }

std::string_view to_string(ParamSetStatus s) {
  switch (s) {
    case ParamSetStatus::ok: return "ok";
    case ParamSetStatus::unknown_name: return "unknown parameter";
    case ParamSetStatus::out_of_range: return "value out of range";
    case ParamSetStatus::not_integer: return "value must be an integer";
    case ParamSetStatus::refused: return "value refused by its component";
  }
  return "?";
}

std::string_view to_string(ParamAddError e) {
  switch (e) {
    case ParamAddError::name_too_long: return "parameter name longer than 16 characters";
    case ParamAddError::name_empty: return "empty parameter name";
    case ParamAddError::duplicate: return "duplicate parameter name";
    case ParamAddError::bad_range: return "default outside [min, max]";
    case ParamAddError::table_full: return "more than 65535 parameters";
  }
  return "?";
}

std::string param_id_from_wire(std::string_view raw) {
  const auto nul = raw.find('\0');
  if (nul != std::string_view::npos) raw = raw.substr(0, nul);
  if (raw.size() > 16) raw = raw.substr(0, 16);
  return std::string{raw};
}

std::optional<ParamAddError> ParamTable::add(ParamSpec spec, Applier apply) {
  if (spec.name.empty()) return ParamAddError::name_empty;
  if (spec.name.size() > 16) return ParamAddError::name_too_long;
  if (find(spec.name)) return ParamAddError::duplicate;
  if (!(spec.min <= spec.default_value && spec.default_value <= spec.max)) return ParamAddError::bad_range;
  if (entries_.size() >= 65535) return ParamAddError::table_full;
  const double v = spec.default_value;
  entries_.push_back(Entry{std::move(spec), v, std::move(apply)});
  return std::nullopt;
}

std::optional<std::size_t> ParamTable::find(std::string_view name) const {
  const std::string id = param_id_from_wire(name);
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (entries_[i].spec.name == id) return i;
  }
  return std::nullopt;
}

ParamValue ParamTable::describe(std::size_t index) const {
  const auto& e = entries_[index];
  return ParamValue{e.spec.name, static_cast<float>(e.value), e.spec.type,
                    static_cast<std::uint16_t>(index), count()};
}

std::optional<ParamValue> ParamTable::by_index(std::size_t index) const {
  if (index >= entries_.size()) return std::nullopt;
  return describe(index);
}

std::optional<ParamValue> ParamTable::by_name(std::string_view name) const {
  const auto i = find(name);
  if (!i) return std::nullopt;
  return describe(*i);
}

std::optional<double> ParamTable::value(std::string_view name) const {
  const auto i = find(name);
  if (!i) return std::nullopt;
  return entries_[*i].value;
}

ParamSetResult ParamTable::set(std::string_view name, float value) {
  const auto i = find(name);
  if (!i) return {ParamSetStatus::unknown_name, std::nullopt};
  auto& e = entries_[*i];
  const double v = value;
  if (!std::isfinite(v) || v < e.spec.min || v > e.spec.max) {
    return {ParamSetStatus::out_of_range, describe(*i)};
  }
  if (is_integer(e.spec.type) && std::floor(v) != v) return {ParamSetStatus::not_integer, describe(*i)};
  if (e.apply && !e.apply(e.spec.name, v)) return {ParamSetStatus::refused, describe(*i)};
  e.value = v;
  return {ParamSetStatus::ok, describe(*i)};
}

std::vector<ParamSpec> ParamTable::specs() const {
  std::vector<ParamSpec> out;
  out.reserve(entries_.size());
  for (const auto& e : entries_) out.push_back(e.spec);
  return out;
}

}  // namespace skytrack::payload
