#pragma once
// CANopen (CiA 301) services and the CiA 402 drive profile, as codecs on `struct can_frame`
// (no I/O, STYLE.md 2). Identifiers (11-bit COB-IDs, node 1…127):
//   NMT        0x000          [command, node]            command 0x01 start, 0x02 stop,
//                                                        0x80 pre-operational, 0x81 reset node,
//                                                        0x82 reset communication
//   EMCY       0x080 + node   [code lo, code hi, error register, 5 manufacturer bytes]
//   TPDO1…4    0x180/0x280/0x380/0x480 + node   (our drives map statusword u16 + position i32)
//   SDO tx     0x580 + node   server → client
//   SDO rx     0x600 + node   client → server
//   Heartbeat  0x700 + node   [state] 0x00 boot-up, 0x04 stopped, 0x05 operational, 0x7F pre-op
// Expedited SDO, 8 bytes, little-endian:
//   byte 0  command: download request 0x23/0x27/0x2B/0x2F (4/3/2/1 data bytes), response 0x60;
//           upload request 0x40, response 0x43/0x47/0x4B/0x4F (or 0x42, size not indicated);
//           abort 0x80
//   byte 1–2 index, byte 3 sub-index, byte 4–7 data (or the abort code)
#include <linux/can.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <skytrack/shared/expected.hpp>

namespace skytrack::gimbal::canopen {

// ---- object dictionary entries used (CiA 301 / CiA 402) -----------------------------------------
inline constexpr std::uint16_t kDeviceType = 0x1000;
inline constexpr std::uint16_t kProducerHeartbeat = 0x1017;  // u16 ms
inline constexpr std::uint16_t kControlword = 0x6040;        // u16
inline constexpr std::uint16_t kStatusword = 0x6041;         // u16
inline constexpr std::uint16_t kModesOfOperation = 0x6060;   // i8
inline constexpr std::uint16_t kModesDisplay = 0x6061;       // i8
inline constexpr std::uint16_t kPositionActual = 0x6064;     // i32 counts
inline constexpr std::uint16_t kTargetPosition = 0x607A;     // i32 counts
inline constexpr std::uint16_t kProfileVelocity = 0x6081;    // u32 counts/s
inline constexpr std::uint16_t kProfileAccel = 0x6083;       // u32 counts/s²
inline constexpr std::uint16_t kProfileDecel = 0x6084;       // u32 counts/s²
inline constexpr std::int8_t kModeProfilePosition = 1;

inline constexpr std::uint32_t kCobNmt = 0x000;
inline constexpr std::uint32_t kCobEmcy = 0x080;
inline constexpr std::uint32_t kCobSdoTx = 0x580;
inline constexpr std::uint32_t kCobSdoRx = 0x600;
inline constexpr std::uint32_t kCobHeartbeat = 0x700;
[[nodiscard]] constexpr std::uint32_t tpdo_cob(int pdo_number, int node) {
  return 0x180u + 0x100u * static_cast<std::uint32_t>(pdo_number - 1) + static_cast<std::uint32_t>(node);
}
[[nodiscard]] constexpr int node_of(std::uint32_t cob) { return static_cast<int>(cob & 0x7Fu); }
[[nodiscard]] constexpr std::uint32_t function_of(std::uint32_t cob) { return cob & 0x780u; }

// ---- NMT and heartbeat ---------------------------------------------------------------------------
enum class NmtCommand : std::uint8_t { start = 0x01, stop = 0x02, pre_operational = 0x80, reset_node = 0x81, reset_communication = 0x82 };
enum class NmtState : std::uint8_t { boot_up = 0x00, stopped = 0x04, operational = 0x05, pre_operational = 0x7F };
[[nodiscard]] std::string_view to_string(NmtState s);
[[nodiscard]] can_frame make_nmt(NmtCommand c, int node);  // node 0 = all nodes
struct NmtRequest {
  NmtCommand command;
  int node;
};
[[nodiscard]] std::optional<NmtRequest> parse_nmt(const can_frame& f);
[[nodiscard]] can_frame make_heartbeat(int node, NmtState s);
[[nodiscard]] std::optional<NmtState> parse_heartbeat(const can_frame& f);

// ---- EMCY ----------------------------------------------------------------------------------------
struct Emergency {
  int node = 0;
  std::uint16_t error_code = 0;   // 0x0000 = error reset / no error
  std::uint8_t error_register = 0;
};
[[nodiscard]] can_frame make_emcy(int node, std::uint16_t code, std::uint8_t error_register);
[[nodiscard]] std::optional<Emergency> parse_emcy(const can_frame& f);
[[nodiscard]] std::string describe_emcy(std::uint16_t code);  // "0x8611 (following error)"

// ---- SDO (expedited only: every object we use fits in 4 bytes) ----------------------------------
enum class SdoAbort : std::uint32_t {
  timeout = 0x05040000,
  bad_command = 0x05040001,
  write_only = 0x06010001,
  read_only = 0x06010002,
  no_object = 0x06020000,
  bad_length = 0x06070010,
  no_subindex = 0x06090011,
  value_range = 0x06090030,
  general = 0x08000000,
  device_state = 0x08000022,
};
[[nodiscard]] std::string describe_abort(std::uint32_t code);

struct SdoAddress {
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  friend bool operator==(const SdoAddress&, const SdoAddress&) = default;
};

// Client side.
[[nodiscard]] can_frame make_sdo_download(int node, SdoAddress a, std::uint32_t value, int size_bytes);
[[nodiscard]] can_frame make_sdo_upload(int node, SdoAddress a);
enum class SdoReplyKind : std::uint8_t { download_ack, upload_data, abort };
struct SdoReply {
  SdoReplyKind kind = SdoReplyKind::download_ack;
  SdoAddress address;
  std::uint32_t value = 0;   // upload data (zero-extended) or the abort code
  int size_bytes = 0;        // upload data size (4 when not indicated)
};
enum class SdoError : std::uint8_t { not_sdo, wrong_length, unsupported_command };
[[nodiscard]] constexpr std::string_view to_string(SdoError e) {
  switch (e) {
    case SdoError::not_sdo: return "not an SDO frame";
    case SdoError::wrong_length: return "SDO frame is not 8 bytes";
    case SdoError::unsupported_command: return "unsupported SDO command specifier (segmented/block)";
  }
  return "?";
}
// Parses a server → client frame (COB 0x580 + node).
[[nodiscard]] expected<SdoReply, SdoError> parse_sdo_reply(const can_frame& f);

// Server side (the simulated drive).
enum class SdoRequestKind : std::uint8_t { download, upload };
struct SdoRequest {
  SdoRequestKind kind = SdoRequestKind::upload;
  SdoAddress address;
  std::uint32_t value = 0;
  int size_bytes = 0;  // 0 = download size not indicated
};
[[nodiscard]] expected<SdoRequest, SdoError> parse_sdo_request(const can_frame& f);
[[nodiscard]] can_frame make_sdo_download_ack(int node, SdoAddress a);
[[nodiscard]] can_frame make_sdo_upload_reply(int node, SdoAddress a, std::uint32_t value, int size_bytes);
[[nodiscard]] can_frame make_sdo_abort(int node, SdoAddress a, std::uint32_t code);

// ---- TPDO with statusword + position actual ------------------------------------------------------
struct StatusPosition {
  std::uint16_t statusword = 0;
  std::int32_t position_counts = 0;
};
[[nodiscard]] can_frame make_status_position_pdo(std::uint32_t cob, StatusPosition v);
[[nodiscard]] std::optional<StatusPosition> parse_status_position_pdo(const can_frame& f);

// ---- CiA 402 power drive state machine ----------------------------------------------------------
//  NotReady → SwitchOnDisabled ─shutdown(0x06)→ ReadyToSwitchOn ─switch on(0x07)→ SwitchedOn
//    ─enable operation(0x0F)→ OperationEnabled;  any ─fault→ FaultReactionActive → Fault
//    ─fault reset (bit 7 rising)→ SwitchOnDisabled;  OperationEnabled ─quick stop(0x02)→ QuickStopActive
enum class DriveState : std::uint8_t {
  not_ready, switch_on_disabled, ready_to_switch_on, switched_on, operation_enabled, quick_stop_active,
  fault_reaction_active, fault, unknown
};
[[nodiscard]] std::string_view to_string(DriveState s);
[[nodiscard]] DriveState decode_state(std::uint16_t statusword);
[[nodiscard]] std::uint16_t encode_state(DriveState s);  // the low bits a drive shows in that state

namespace cw {  // controlword (0x6040) bits and commands
inline constexpr std::uint16_t kSwitchOn = 1u << 0;
inline constexpr std::uint16_t kEnableVoltage = 1u << 1;
inline constexpr std::uint16_t kQuickStop = 1u << 2;  // active low
inline constexpr std::uint16_t kEnableOperation = 1u << 3;
inline constexpr std::uint16_t kNewSetPoint = 1u << 4;        // profile position
inline constexpr std::uint16_t kChangeImmediately = 1u << 5;  // profile position
inline constexpr std::uint16_t kRelative = 1u << 6;
inline constexpr std::uint16_t kFaultReset = 1u << 7;
inline constexpr std::uint16_t kHalt = 1u << 8;
inline constexpr std::uint16_t kShutdown = 0x0006;
inline constexpr std::uint16_t kSwitchOnCmd = 0x0007;
inline constexpr std::uint16_t kEnableOperationCmd = 0x000F;
inline constexpr std::uint16_t kDisableVoltage = 0x0000;
}  // namespace cw
namespace sw {  // statusword (0x6041) bits beyond the state
inline constexpr std::uint16_t kFault = 1u << 3;
inline constexpr std::uint16_t kWarning = 1u << 7;
inline constexpr std::uint16_t kRemote = 1u << 9;
inline constexpr std::uint16_t kTargetReached = 1u << 10;
inline constexpr std::uint16_t kSetPointAck = 1u << 12;   // profile position
inline constexpr std::uint16_t kFollowingError = 1u << 13;
}  // namespace sw

// The controlword that moves a drive from `s` one step toward OperationEnabled (fault reset from
// Fault, which needs a rising edge: send 0 first when the previous controlword had bit 7 set).
[[nodiscard]] std::optional<std::uint16_t> next_controlword(DriveState s);

}  // namespace skytrack::gimbal::canopen
