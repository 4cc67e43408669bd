#pragma once
// A joystick for tests: SDL2's virtual joystick driver (SDL_JoystickAttachVirtualEx), read by the code under
// test through the normal joystick API, like a USB pad (this machine has no /dev/input or /dev/uinput).
// It exists only inside the process that attached it. Header-only: include it from targets that link SDL2.
#include <SDL.h>

#include <cstdint>

namespace skytrack::test {

class VirtualPad {
 public:
  static constexpr const char* kName = "skytrack virtual pad";

  VirtualPad() = default;
  ~VirtualPad() { (void)unplug(); }
  VirtualPad(const VirtualPad&) = delete;
  VirtualPad& operator=(const VirtualPad&) = delete;

  // Attaches a 2-axis, 4-button pad and opens it; false (SDL_GetError() says why) when SDL refuses.
  [[nodiscard]] bool plug() {
    SDL_VirtualJoystickDesc desc{};
    desc.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
    desc.type = SDL_JOYSTICK_TYPE_GAMECONTROLLER;
    desc.naxes = 2;
    desc.nbuttons = 4;
    desc.name = kName;
    index_ = SDL_JoystickAttachVirtualEx(&desc);
    if (index_ < 0) return false;
    handle_ = SDL_JoystickOpen(index_);
    return handle_ != nullptr;
  }
  // Closes and detaches it (the reader sees the pad removed); true when it is gone or was never there.
  [[nodiscard]] bool unplug() {
    if (handle_ == nullptr) return true;
    SDL_JoystickClose(handle_);
    handle_ = nullptr;
    return SDL_JoystickDetachVirtual(index_) == 0;
  }
  void set_axes(std::int16_t x, std::int16_t y) {
    SDL_JoystickSetVirtualAxis(handle_, 0, x);
    SDL_JoystickSetVirtualAxis(handle_, 1, y);
  }
  void set_button(int button, bool pressed) {
    SDL_JoystickSetVirtualButton(handle_, button, pressed ? SDL_PRESSED : SDL_RELEASED);
  }

 private:
  int index_ = -1;
  SDL_Joystick* handle_ = nullptr;
};

}  // namespace skytrack::test
