#!/usr/bin/env python3
"""Generates skytrack's C++ MAVLink messages from the dialect XML (stdlib only; run by CMake at build time).

    mavgen_cpp.py DIALECT.xml OUT_DIR

writes
    OUT_DIR/include/skytrack/protocol/messages.hpp   enums, one struct per message, the Message variant
    OUT_DIR/src/dialect_table.cpp                    the runtime registry (registry.hpp) for generic tools
    OUT_DIR/skytrack_dialect.json                    the same registry for non-C++ peers (conformance tests)

Rules (mavlink-devguide guide/serialization.md, pymavlink mavparse.py):
  wire order  = stable sort of the non-extension fields by element size, largest first; extensions appended
                in XML order;
  CRC_EXTRA   = CRC-16/MCRF4XX over "NAME " then, per non-extension field in wire order, "type " "name "
                and for arrays one byte of length; folded to (crc & 0xFF) ^ (crc >> 8);
                uint8_t_mavlink_version is hashed as uint8_t.
Files are only rewritten when their content changes, so a rebuild does not recompile everything.
"""
import json
import os
import re
import sys
import xml.etree.ElementTree as ET

TYPES = {  # xml type -> (C++ type, size, registry FieldType)
    "uint8_t": ("std::uint8_t", 1, "uint8"), "int8_t": ("std::int8_t", 1, "int8"),
    "uint16_t": ("std::uint16_t", 2, "uint16"), "int16_t": ("std::int16_t", 2, "int16"),
    "uint32_t": ("std::uint32_t", 4, "uint32"), "int32_t": ("std::int32_t", 4, "int32"),
    "uint64_t": ("std::uint64_t", 8, "uint64"), "int64_t": ("std::int64_t", 8, "int64"),
    "float": ("float", 4, "float32"), "double": ("double", 8, "float64"), "char": ("char", 1, "char_"),
    "uint8_t_mavlink_version": ("std::uint8_t", 1, "uint8"),
}
CXX_KEYWORDS = {"int", "char", "float", "double", "bool", "class", "struct", "default", "delete", "new",
                "register", "template", "union", "unsigned", "signed", "short", "long", "auto", "this"}


class DialectError(Exception):
    pass


def x25(data, crc=0xFFFF):
    for b in data:
        tmp = b ^ (crc & 0xFF)
        tmp = (tmp ^ (tmp << 4)) & 0xFF
        crc = ((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4)) & 0xFFFF
    return crc


class Field:
    def __init__(self, el, extension, msg_name):
        self.name = el.get("name")
        raw = el.get("type")
        m = re.fullmatch(r"([a-z0-9_]+)(?:\[(\d+)\])?", raw or "")
        if not m or m.group(1) not in TYPES:
            raise DialectError(f"{msg_name}.{self.name}: unknown type '{raw}'")
        self.xml_type = m.group(1)
        self.array_length = int(m.group(2)) if m.group(2) else 0
        if self.array_length == 0 and self.xml_type == "char":
            raise DialectError(f"{msg_name}.{self.name}: a char field must be an array")
        self.cxx_type, self.size, self.field_type = TYPES[self.xml_type]
        self.extension = extension
        self.enum = el.get("enum", "")
        self.units = el.get("units", "")
        self.description = " ".join((el.text or "").split())
        self.offset = 0
        if self.name in CXX_KEYWORDS or not re.fullmatch(r"[a-z_][a-z0-9_]*", self.name or ""):
            raise DialectError(f"{msg_name}: field name '{self.name}' is not a usable identifier")

    @property
    def wire_bytes(self):
        return self.size * max(1, self.array_length)

    @property
    def crc_type(self):
        return "uint8_t" if self.xml_type == "uint8_t_mavlink_version" else self.xml_type


class Message:
    def __init__(self, el, source):
        self.name = el.get("name")
        self.id = int(el.get("id"))
        self.source = source
        self.description = " ".join((el.findtext("description") or "").split())
        self.fields = []
        extension = False
        for child in el:
            if child.tag == "extensions":
                extension = True
            elif child.tag == "field":
                self.fields.append(Field(child, extension, self.name))
        if not self.fields:
            raise DialectError(f"{self.name}: no fields")
        if len(self.fields) > 64:
            raise DialectError(f"{self.name}: more than 64 fields")
        names = [f.name for f in self.fields]
        if len(set(names)) != len(names):
            raise DialectError(f"{self.name}: duplicate field names")
        base = [f for f in self.fields if not f.extension]
        ext = [f for f in self.fields if f.extension]
        self.wire = sorted(base, key=lambda f: -f.size) + ext  # sorted() is stable
        offset = 0
        for f in self.wire:
            f.offset = offset
            offset += f.wire_bytes
        self.max_len = offset
        self.min_len = sum(f.wire_bytes for f in base)
        if self.max_len > 255:
            raise DialectError(f"{self.name}: payload of {self.max_len} bytes exceeds 255")
        crc = x25((self.name + " ").encode())
        for f in base_wire(self):
            crc = x25((f.crc_type + " ").encode(), crc)
            crc = x25((f.name + " ").encode(), crc)
            if f.array_length:
                crc = x25(bytes([f.array_length]), crc)
        self.crc_extra = (crc & 0xFF) ^ (crc >> 8)

    @property
    def cxx_name(self):
        return camel(self.name)


def base_wire(msg):
    return [f for f in msg.wire if not f.extension]


class Enum:
    def __init__(self, el):
        self.name = el.get("name")
        self.bitmask = el.get("bitmask") == "true"
        self.description = " ".join((el.findtext("description") or "").split())
        self.entries = []
        for e in el.findall("entry"):
            self.entries.append((e.get("name"), int(e.get("value"), 0),
                                 " ".join((e.findtext("description") or "").split())))
        if not self.entries:
            raise DialectError(f"enum {self.name}: no entries")

    def merge(self, other):
        known = {n for n, _, _ in self.entries}
        self.entries += [e for e in other.entries if e[0] not in known]

    def short_names(self):
        names = [n for n, _, _ in self.entries]
        prefix = self.name + "_"
        if not all(n.startswith(prefix) for n in names):
            prefix = os.path.commonprefix(names)
            prefix = prefix[: prefix.rfind("_") + 1]
        out = []
        for n in names:
            s = n[len(prefix):]
            out.append("_" + s if s[:1].isdigit() else s)
        return out

    @property
    def cxx_name(self):
        return camel(self.name)

    def underlying(self):
        values = [v for _, v, _ in self.entries]
        if min(values) < 0:
            return "std::int32_t"
        top = max(values)
        return "std::uint8_t" if top < 256 else "std::uint16_t" if top < 65536 else "std::uint32_t"


def camel(name):
    return "".join(p.capitalize() for p in name.lower().split("_"))


def load(path, seen=None, messages=None, enums=None):
    seen = set() if seen is None else seen
    messages = {} if messages is None else messages
    enums = {} if enums is None else enums
    path = os.path.realpath(path)
    if path in seen:
        return messages, enums, seen
    seen.add(path)
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        raise DialectError(f"{path}: {e}")
    for inc in root.findall("include"):
        load(os.path.join(os.path.dirname(path), inc.text.strip()), seen, messages, enums)
    for el in root.iter("enum"):
        e = Enum(el)
        if e.name in enums:
            enums[e.name].merge(e)
        else:
            enums[e.name] = e
    for el in root.iter("message"):
        m = Message(el, os.path.basename(path))
        for other in messages.values():
            if other.id == m.id or other.name == m.name:
                raise DialectError(f"{m.name} ({m.id}) clashes with {other.name} ({other.id})")
        messages[m.id] = m
    return messages, enums, seen


def comment(text, indent):
    if not text:
        return ""
    words, lines, line = text.split(), [], ""
    for w in words:
        if len(line) + len(w) + 1 > 100 - indent - 3:
            lines.append(line)
            line = w
        else:
            line = (line + " " + w).strip()
    lines.append(line)
    return "".join(" " * indent + "// " + l + "\n" for l in lines)


def gen_enum(e):
    """One enum class and its to_string()."""
    o = []
    o.append(comment(e.description, 0))
    o.append(f"// XML enum {e.name}{' (bitmask)' if e.bitmask else ''}\n")
    o.append(f"enum class {e.cxx_name} : {e.underlying()} {{\n")
    for (full, value, desc), short in zip(e.entries, e.short_names()):
        o.append(f"  {short} = {value},  // {full}\n")
    o.append("};\n")
    o.append(f"[[nodiscard]] constexpr std::string_view to_string({e.cxx_name} v) {{\n  switch (v) {{\n")
    done = set()
    for (full, value, _), short in zip(e.entries, e.short_names()):
        if value in done:
            continue
        done.add(value)
        o.append(f"    case {e.cxx_name}::{short}: return \"{full}\";\n")
    o.append("  }\n  return \"unknown\";\n}\n\n")
    return "".join(o)


def wire_calls(m, verb, buffer, prefix):
    """serialize()'s puts and deserialize()'s gets: one wire::put/get (or _array) per field, in wire order."""
    return [f"    wire::{verb}{'_array' if f.array_length else ''}({buffer}.data() + {f.offset}, {prefix}{f.name});\n"
            for f in m.wire]


def gen_message(m):
    """One message struct: constants, fields, serialize(), deserialize(), ==."""
    o = []
    o.append(comment(m.description, 0))
    layout = " ".join(f"{f.offset}:{f.name}{'*' if f.extension else ''}" for f in m.wire)
    o.append(comment(f"{m.name} ({m.id}) from {m.source}. Wire layout (offset:field, * = extension): "
                     + layout, 0))
    o.append(f"struct {m.cxx_name} {{\n")
    o.append(f"  static constexpr std::uint32_t ID = {m.id};\n")
    o.append(f"  static constexpr std::string_view NAME = \"{m.name}\";\n")
    o.append(f"  static constexpr std::uint8_t CRC_EXTRA = {m.crc_extra};\n")
    o.append(f"  static constexpr std::size_t MIN_LEN = {m.min_len};  // without extensions\n")
    o.append(f"  static constexpr std::size_t MAX_LEN = {m.max_len};  // with extensions\n\n")
    for f in m.fields:
        t = f"std::array<{f.cxx_type}, {f.array_length}>" if f.array_length else f.cxx_type
        init = "{3}" if f.xml_type == "uint8_t_mavlink_version" else "{}"
        units = f" [{f.units}]" if f.units else ""
        enum = f" ({f.enum})" if f.enum else ""
        desc = f.description
        if len(desc) > 70:
            desc = desc[:67].rstrip() + "..."
        ext = " (extension)" if f.extension else ""
        o.append(f"  {t} {f.name}{init};  //{units}{enum}{ext} {desc}\n")
    o.append("\n  [[nodiscard]] std::array<std::uint8_t, MAX_LEN> serialize() const {\n")
    o.append("    std::array<std::uint8_t, MAX_LEN> out{};\n")
    o += wire_calls(m, "put", "out", "")
    o.append("    return out;\n  }\n")
    o.append(f"  [[nodiscard]] static {m.cxx_name} deserialize(std::span<const std::uint8_t> payload) {{\n")
    o.append("    const auto in = wire::zero_filled<MAX_LEN>(payload);\n")
    o.append(f"    {m.cxx_name} m;\n")
    o += wire_calls(m, "get", "in", "m.")
    o.append("    return m;\n  }\n")
    o.append(f"  friend bool operator==(const {m.cxx_name}&, const {m.cxx_name}&) = default;\n")
    o.append("};\n\n")
    return "".join(o)


def gen_message_variant(messages):
    """The Message variant and what works on any message: decode_message, message_id, serialize_message."""
    o = []
    names = [f"msg::{m.cxx_name}" for m in sorted(messages.values(), key=lambda m: m.id)]
    o.append("// Every message of the dialect, for std::visit.\nusing Message = std::variant<\n    ")
    o.append(",\n    ".join(names) + ">;\n\n")
    o.append("// The typed message for a payload (any length: zero-filled), or nullopt for an id not in the dialect.\n")
    o.append("[[nodiscard]] inline std::optional<Message> decode_message(std::uint32_t msgid,\n"
             "                                                     std::span<const std::uint8_t> payload) {\n"
             "  switch (msgid) {\n")
    for n in names:
        o.append(f"    case {n}::ID: return Message{{{n}::deserialize(payload)}};\n")
    o.append("    default: return std::nullopt;\n  }\n}\n\n")
    o.append("[[nodiscard]] inline std::uint32_t message_id(const Message& m) {\n"
             "  return std::visit([](const auto& x) { return std::remove_cvref_t<decltype(x)>::ID; }, m);\n}\n\n")
    o.append("// The full (untruncated) payload of any message, and its length.\n"
             "struct SerializedPayload {\n  std::array<std::uint8_t, 255> bytes{};\n  std::size_t size = 0;\n};\n"
             "[[nodiscard]] inline SerializedPayload serialize_message(const Message& m) {\n"
             "  return std::visit([](const auto& x) {\n    SerializedPayload p;\n    const auto b = x.serialize();\n"
             "    for (std::size_t i = 0; i < b.size(); ++i) p.bytes[i] = b[i];\n    p.size = b.size();\n"
             "    return p;\n  }, m);\n}\n\n")
    return "".join(o)


def gen_header(messages, enums):
    o = []
    o.append("#pragma once\n// GENERATED by protocol/generator/mavgen_cpp.py from protocol/dialect/skytrack.xml: do not edit.\n")
    o.append("// One struct per message: fields in XML order under their XML names, serialize() to the full\n"
             "// (untruncated) payload in wire order, deserialize() from a payload of any length (zero-filled).\n")
    o.append("#include <array>\n#include <cstddef>\n#include <cstdint>\n#include <optional>\n#include <span>\n"
             "#include <string_view>\n#include <variant>\n\n#include <skytrack/protocol/wire.hpp>\n\n")
    o.append("namespace skytrack::protocol {\n\n")
    for e in sorted(enums.values(), key=lambda e: e.name):
        o.append(gen_enum(e))
    o.append("namespace msg {\n\n")
    for m in sorted(messages.values(), key=lambda m: m.id):
        o.append(gen_message(m))
    o.append("}  // namespace msg\n\n")
    o.append(gen_message_variant(messages))
    o.append("}  // namespace skytrack::protocol\n")
    return "".join(o)


def gen_table(messages):
    o = ["// GENERATED by protocol/generator/mavgen_cpp.py from protocol/dialect/skytrack.xml: do not edit.\n",
         "#include <skytrack/protocol/registry.hpp>\n\n#include <algorithm>\n#include <array>\n\n",
         "namespace skytrack::protocol {\nnamespace {\n\n"]
    ms = sorted(messages.values(), key=lambda m: m.id)
    for m in ms:
        o.append(f"constexpr std::array<FieldInfo, {len(m.fields)}> fields_{m.id}{{{{\n")
        for f in m.fields:
            o.append(f"    {{\"{f.name}\", FieldType::{f.field_type}, {f.array_length}, {f.offset}, "
                     f"{'true' if f.extension else 'false'}, \"{f.enum}\", \"{f.units}\"}},\n")
        o.append("}};\n")
    o.append(f"\nconstexpr std::array<MessageInfo, {len(ms)}> messages{{{{\n")
    for m in ms:
        o.append(f"    {{{m.id}, \"{m.name}\", {m.crc_extra}, {m.min_len}, {m.max_len}, fields_{m.id}}},\n")
    o.append("}};\n\n}  // namespace\n\n")
    o.append("std::span<const MessageInfo> all_messages() { return messages; }\n\n"
             "const MessageInfo* find_message(std::uint32_t id) {\n"
             "  const auto* it = std::lower_bound(messages.begin(), messages.end(), id,\n"
             "                                    [](const MessageInfo& m, std::uint32_t v) { return m.id < v; });\n"
             "  return it != messages.end() && it->id == id ? &*it : nullptr;\n}\n\n"
             "const MessageInfo* find_message(std::string_view name) {\n"
             "  for (const auto& m : messages) {\n    if (m.name == name) return &m;\n  }\n  return nullptr;\n}\n\n"
             "}  // namespace skytrack::protocol\n")
    return "".join(o)


def gen_json(messages):
    out = []
    for m in sorted(messages.values(), key=lambda m: m.id):
        out.append({"id": m.id, "name": m.name, "crc_extra": m.crc_extra, "min_len": m.min_len,
                    "max_len": m.max_len,
                    "fields": [{"name": f.name, "type": f.xml_type, "array_length": f.array_length,
                                "offset": f.offset, "extension": f.extension} for f in m.wire]})
    return json.dumps({"messages": out}, indent=1) + "\n"


def write_if_changed(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    try:
        with open(path, encoding="utf-8") as f:
            if f.read() == text:
                return
    except OSError:
        pass
    with open(path + ".tmp", "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    try:
        messages, enums, _ = load(argv[1])
        for m in messages.values():
            for f in m.fields:
                if f.enum and f.enum not in enums:
                    raise DialectError(f"{m.name}.{f.name}: enum {f.enum} is not defined")
    except DialectError as e:
        print(f"mavgen_cpp: {e}", file=sys.stderr)
        return 1
    out = argv[2]
    write_if_changed(os.path.join(out, "include/skytrack/protocol/messages.hpp"), gen_header(messages, enums))
    write_if_changed(os.path.join(out, "src/dialect_table.cpp"), gen_table(messages))
    write_if_changed(os.path.join(out, "skytrack_dialect.json"), gen_json(messages))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
