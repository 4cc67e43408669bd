#pragma once
// The SDL2 joystick reader: joystick subsystem only (no video, no display needed), hot-plug aware.
// Owns SDL's joystick subsystem for its lifetime (SDL counts subsystem users, so a test may also use
// SDL, e.g. to attach a virtual joystick). Not thread-safe: poll from one thread.
#include <memory>
#include <string>

#include "skytrack/gcs/joystick/shaping.hpp"
#include "skytrack/shared/expected.hpp"

namespace skytrack::gcs {

class SdlJoystick {
 public:
  // Initialises SDL's joystick subsystem; fails with SDL's reason.
  [[nodiscard]] static expected<std::unique_ptr<SdlJoystick>, std::string> open(std::string device_match);
  ~SdlJoystick();
  SdlJoystick(const SdlJoystick&) = delete;
  SdlJoystick& operator=(const SdlJoystick&) = delete;

  // Pumps SDL, handles plug/unplug, reads the current state. Not connected -> connected = false.
  [[nodiscard]] JoystickSample poll();
  // Latest hot-plug event text ("joystick connected: NAME" / "joystick removed"), cleared on read.
  [[nodiscard]] std::string take_event();

 private:
  explicit SdlJoystick(std::string device_match) : match_{std::move(device_match)} {}
  void try_open();
  void close();

  std::string match_;
  void* joystick_ = nullptr;  // SDL_Joystick*, kept opaque so SDL stays out of this header
  int instance_id_ = -1;
  std::string event_;
};

}  // namespace skytrack::gcs
