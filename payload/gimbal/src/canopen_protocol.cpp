#include <skytrack/gimbal/canopen_protocol.hpp>

#include <array>
#include <cstdio>

namespace skytrack::gimbal::canopen {
namespace {

void put_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v & 0xFF);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFF);
}
std::uint16_t get_u16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
std::uint32_t get_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
can_frame frame(std::uint32_t cob, std::uint8_t len) {
  can_frame f{};
  f.can_id = cob & CAN_SFF_MASK;
  f.len = len;
  return f;
}
bool is_plain_data(const can_frame& f) { return (f.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) == 0; }
std::string hex16(std::uint16_t v) {
  std::array<char, 8> b{};
  std::snprintf(b.data(), b.size(), "0x%04X", v);
  return b.data();
}
std::string hex32(std::uint32_t v) {
  std::array<char, 12> b{};
  std::snprintf(b.data(), b.size(), "0x%08X", v);
  return b.data();
}
can_frame sdo(std::uint32_t base, int node, std::uint8_t command, SdoAddress a, std::uint32_t data) {
  can_frame f = frame(base + static_cast<std::uint32_t>(node), 8);
  f.data[0] = command;
  put_u16(&f.data[1], a.index);
  f.data[3] = a.subindex;
  put_u32(&f.data[4], data);
  return f;
}
std::uint32_t mask_to_size(std::uint32_t v, int size) {
  return size >= 4 ? v : (v & ((1u << (8 * size)) - 1u));
}
// An expedited transfer of 1–4 bytes (a size outside that sends 4): `specifier` (ccs = 1 download, scs = 2
// upload reply) in bits 5–7, n = 4 − size unused bytes in bits 2–3, e = 1, s = 1.
can_frame expedited_sdo(std::uint32_t base, int node, std::uint8_t specifier, SdoAddress a, std::uint32_t value,
                        int size_bytes) {
  const int size = size_bytes < 1 ? 4 : (size_bytes > 4 ? 4 : size_bytes);
  const auto cmd = static_cast<std::uint8_t>((specifier << 5) | ((4 - size) << 2) | 0x03);
  return sdo(base, node, cmd, a, mask_to_size(value, size));
}
// What every SDO frame has, requests and replies alike: the COB function `base`, 8 bytes, the object
// address in bytes 1–3. Returns the command byte.
expected<std::uint8_t, SdoError> sdo_command(const can_frame& f, std::uint32_t base, SdoAddress& address) {
  if (!is_plain_data(f) || function_of(f.can_id) != base) return unexpected(SdoError::not_sdo);
  if (f.len != 8) return unexpected(SdoError::wrong_length);
  address = {get_u16(&f.data[1]), f.data[3]};
  return f.data[0];
}
// An expedited command byte's size: 4 − n when s = 1 says it; 0 when it is not indicated.
int indicated_size(std::uint8_t cmd) { return (cmd & 0x01) ? 4 - ((cmd >> 2) & 0x03) : 0; }

}  // namespace

std::string_view to_string(NmtState s) {
  switch (s) {
    case NmtState::boot_up: return "boot-up";
    case NmtState::stopped: return "stopped";
    case NmtState::operational: return "operational";
    case NmtState::pre_operational: return "pre-operational";
  }
  return "?";
}

can_frame make_nmt(NmtCommand c, int node) {
  can_frame f = frame(kCobNmt, 2);
  f.data[0] = static_cast<std::uint8_t>(c);
  f.data[1] = static_cast<std::uint8_t>(node);
  return f;
}

std::optional<NmtRequest> parse_nmt(const can_frame& f) {
  if (!is_plain_data(f) || (f.can_id & CAN_SFF_MASK) != kCobNmt || f.len != 2) return std::nullopt;
  switch (f.data[0]) {
    case 0x01: case 0x02: case 0x80: case 0x81: case 0x82:
      return NmtRequest{static_cast<NmtCommand>(f.data[0]), f.data[1]};
    default: return std::nullopt;
  }
}

can_frame make_heartbeat(int node, NmtState s) {
  can_frame f = frame(kCobHeartbeat + static_cast<std::uint32_t>(node), 1);
  f.data[0] = static_cast<std::uint8_t>(s);
  return f;
}

std::optional<NmtState> parse_heartbeat(const can_frame& f) {
  if (!is_plain_data(f) || function_of(f.can_id) != kCobHeartbeat || f.len != 1 || node_of(f.can_id) == 0) return std::nullopt;
  switch (f.data[0] & 0x7F) {  // bit 7 is the legacy node-guarding toggle
    case 0x00: return NmtState::boot_up;
    case 0x04: return NmtState::stopped;
    case 0x05: return NmtState::operational;
    case 0x7F: return NmtState::pre_operational;
    default: return std::nullopt;
  }
}

can_frame make_emcy(int node, std::uint16_t code, std::uint8_t error_register) {
  can_frame f = frame(kCobEmcy + static_cast<std::uint32_t>(node), 8);
  put_u16(&f.data[0], code);
  f.data[2] = error_register;
  return f;
}

std::optional<Emergency> parse_emcy(const can_frame& f) {
  // 0x080 itself is SYNC; EMCY is 0x081…0x0FF with 8 data bytes.
  if (!is_plain_data(f) || function_of(f.can_id) != kCobEmcy || node_of(f.can_id) == 0 || f.len != 8) return std::nullopt;
  return Emergency{node_of(f.can_id), get_u16(&f.data[0]), f.data[2]};
}

std::string describe_emcy(std::uint16_t code) {
  std::string what;
  switch (code & 0xFF00) {
    case 0x0000: what = "error reset / no error"; break;
    case 0x2300: what = "output current"; break;
    case 0x3200: what = "DC link voltage"; break;
    case 0x4200: what = "temperature"; break;
    case 0x5500: what = "data storage"; break;
    case 0x8100: what = "communication"; break;
    case 0x8600: what = "positioning controller"; break;
    default: what = "device error"; break;
  }
  if (code == 0x8611) what = "following error";
  if (code == 0x8130) what = "heartbeat/life guard error";
  return hex16(code) + " (" + what + ")";
}

std::string describe_abort(std::uint32_t code) {
  std::string what;
  switch (static_cast<SdoAbort>(code)) {
    case SdoAbort::timeout: what = "SDO protocol timed out"; break;
    case SdoAbort::bad_command: what = "command specifier not valid"; break;
    case SdoAbort::write_only: what = "attempt to read a write-only object"; break;
    case SdoAbort::read_only: what = "attempt to write a read-only object"; break;
    case SdoAbort::no_object: what = "object does not exist"; break;
    case SdoAbort::bad_length: what = "data type length does not match"; break;
    case SdoAbort::no_subindex: what = "sub-index does not exist"; break;
    case SdoAbort::value_range: what = "value range exceeded"; break;
    case SdoAbort::general: what = "general error"; break;
    case SdoAbort::device_state: what = "not possible in the present device state"; break;
    default: what = "abort"; break;
  }
  return hex32(code) + " (" + what + ")";
}

can_frame make_sdo_download(int node, SdoAddress a, std::uint32_t value, int size_bytes) {
  return expedited_sdo(kCobSdoRx, node, 1, a, value, size_bytes);
}

can_frame make_sdo_upload(int node, SdoAddress a) { return sdo(kCobSdoRx, node, 0x40, a, 0); }

expected<SdoReply, SdoError> parse_sdo_reply(const can_frame& f) {
  SdoReply r;
  const auto command = sdo_command(f, kCobSdoTx, r.address);
  if (!command) return unexpected(command.error());
  const std::uint8_t cmd = *command;
  if (cmd == 0x80) {
    r.kind = SdoReplyKind::abort;
    r.value = get_u32(&f.data[4]);
    return r;
  }
  if (cmd == 0x60) {
    r.kind = SdoReplyKind::download_ack;
    return r;
  }
  if ((cmd & 0xE0) == 0x40 && (cmd & 0x02) != 0) {  // scs = 2, expedited
    r.kind = SdoReplyKind::upload_data;
    r.size_bytes = indicated_size(cmd) == 0 ? 4 : indicated_size(cmd);
    r.value = mask_to_size(get_u32(&f.data[4]), r.size_bytes);
    return r;
  }
  return unexpected(SdoError::unsupported_command);
}

expected<SdoRequest, SdoError> parse_sdo_request(const can_frame& f) {
  SdoRequest r;
  const auto command = sdo_command(f, kCobSdoRx, r.address);
  if (!command) return unexpected(command.error());
  const std::uint8_t cmd = *command;
  if (cmd == 0x40) {
    r.kind = SdoRequestKind::upload;
    return r;
  }
  if ((cmd & 0xE0) == 0x20 && (cmd & 0x02) != 0) {  // ccs = 1, expedited
    r.kind = SdoRequestKind::download;
    r.size_bytes = indicated_size(cmd);
    r.value = mask_to_size(get_u32(&f.data[4]), r.size_bytes == 0 ? 4 : r.size_bytes);
    return r;
  }
  return unexpected(SdoError::unsupported_command);
}

can_frame make_sdo_download_ack(int node, SdoAddress a) { return sdo(kCobSdoTx, node, 0x60, a, 0); }

can_frame make_sdo_upload_reply(int node, SdoAddress a, std::uint32_t value, int size_bytes) {
  return expedited_sdo(kCobSdoTx, node, 2, a, value, size_bytes);
}

can_frame make_sdo_abort(int node, SdoAddress a, std::uint32_t code) { return sdo(kCobSdoTx, node, 0x80, a, code); }

can_frame make_status_position_pdo(std::uint32_t cob, StatusPosition v) {
  can_frame f = frame(cob, 6);
  put_u16(&f.data[0], v.statusword);
  put_u32(&f.data[2], static_cast<std::uint32_t>(v.position_counts));
  return f;
}

std::optional<StatusPosition> parse_status_position_pdo(const can_frame& f) {
  if (!is_plain_data(f) || f.len != 6) return std::nullopt;
  return StatusPosition{get_u16(&f.data[0]), static_cast<std::int32_t>(get_u32(&f.data[2]))};
}

std::string_view to_string(DriveState s) {
  switch (s) {
    case DriveState::not_ready: return "not ready to switch on";
    case DriveState::switch_on_disabled: return "switch on disabled";
    case DriveState::ready_to_switch_on: return "ready to switch on";
    case DriveState::switched_on: return "switched on";
    case DriveState::operation_enabled: return "operation enabled";
    case DriveState::quick_stop_active: return "quick stop active";
    case DriveState::fault_reaction_active: return "fault reaction active";
    case DriveState::fault: return "fault";
    case DriveState::unknown: return "unknown";
  }
  return "?";
}

DriveState decode_state(std::uint16_t s) {
  const unsigned a = s & 0x4Fu;
  const unsigned b = s & 0x6Fu;
  if (a == 0x00) return DriveState::not_ready;
  if (a == 0x40) return DriveState::switch_on_disabled;
  if (b == 0x21) return DriveState::ready_to_switch_on;
  if (b == 0x23) return DriveState::switched_on;
  if (b == 0x27) return DriveState::operation_enabled;
  if (b == 0x07) return DriveState::quick_stop_active;
  if (a == 0x0F) return DriveState::fault_reaction_active;
  if (a == 0x08) return DriveState::fault;
  return DriveState::unknown;
}

std::uint16_t encode_state(DriveState s) {
  switch (s) {
    case DriveState::not_ready: return 0x0000;
    case DriveState::switch_on_disabled: return 0x0040;
    case DriveState::ready_to_switch_on: return 0x0021;
    case DriveState::switched_on: return 0x0023;
    case DriveState::operation_enabled: return 0x0027;
    case DriveState::quick_stop_active: return 0x0007;
    case DriveState::fault_reaction_active: return 0x000F;
    case DriveState::fault: return 0x0008;
    case DriveState::unknown: return 0x0000;
  }
  return 0;
}

std::optional<std::uint16_t> next_controlword(DriveState s) {
  switch (s) {
    case DriveState::switch_on_disabled: return cw::kShutdown;
    case DriveState::ready_to_switch_on: return cw::kSwitchOnCmd;
    case DriveState::switched_on: return cw::kEnableOperationCmd;
    case DriveState::quick_stop_active: return cw::kDisableVoltage;
    case DriveState::fault: return cw::kFaultReset;
    default: return std::nullopt;
  }
}

}  // namespace skytrack::gimbal::canopen
