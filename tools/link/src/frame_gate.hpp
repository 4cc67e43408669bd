#pragma once
// skytrack-link's return-path gate (relay.hpp): whether a datagram holds an authenticated MAVLink frame,
// judged on the bytes as read (the relay forwards them unchanged). A frame authenticates when it parses
// with a good checksum (the dialect's CRC_EXTRA) and, with a key, verifies: signature, and a timestamp
// above its stream's last one, so a frame captured off the air and sent again from elsewhere does not
// pass. The only part of skytrack-link that needs protocol/, so it lives with the program, not in
// skytrack::linkemu.
#include <memory>
#include <optional>
#include <string>

#include "skytrack/linkemu/emulator_config.hpp"
#include "skytrack/linkemu/relay.hpp"
#include "skytrack/shared/clock.hpp"
#include "skytrack/shared/expected.hpp"

namespace skytrack::link::emu {

// The gates for both sides from the config (none with return_path: any); the error names the key
// file and what is wrong with it.
[[nodiscard]] expected<Gates, std::string> make_gates(const EmulatorConfig& config, const Clock& clock);

}  // namespace skytrack::link::emu
