#include "skytrack/gcs/joystick/sdl_joystick.hpp"

#include <SDL.h>

#include <utility>

namespace skytrack::gcs {

namespace {
SDL_Joystick* as_sdl(void* j) { return static_cast<SDL_Joystick*>(j); }
}  // namespace

expected<std::unique_ptr<SdlJoystick>, std::string> SdlJoystick::open(std::string device_match) {
  // Background events keep arriving when no window has focus (there is no window at all here).
  SDL_SetHint(SDL_HINT_JOYSTICK_ALLOW_BACKGROUND_EVENTS, "1");
  if (SDL_InitSubSystem(SDL_INIT_JOYSTICK) != 0) {
    return unexpected(std::string{"SDL joystick init failed: "} + SDL_GetError());
  }
  auto self = std::unique_ptr<SdlJoystick>(new SdlJoystick(std::move(device_match)));
  self->try_open();
  return self;
}

SdlJoystick::~SdlJoystick() {
  close();
  SDL_QuitSubSystem(SDL_INIT_JOYSTICK);
}

void SdlJoystick::close() {
  if (joystick_ != nullptr) SDL_JoystickClose(as_sdl(joystick_));
  joystick_ = nullptr;
  instance_id_ = -1;
}

void SdlJoystick::try_open() {
  if (joystick_ != nullptr) return;
  const int count = SDL_NumJoysticks();
  for (int i = 0; i < count; ++i) {
    const char* name = SDL_JoystickNameForIndex(i);
    const std::string n = name != nullptr ? name : "";
    if (!match_.empty() && n.find(match_) == std::string::npos) continue;
    SDL_Joystick* j = SDL_JoystickOpen(i);
    if (j == nullptr) continue;
    joystick_ = j;
    instance_id_ = SDL_JoystickInstanceID(j);
    event_ = "joystick connected: " + n;
    return;
  }
}

JoystickSample SdlJoystick::poll() {
  SDL_JoystickUpdate();
  SDL_Event ev;
  while (SDL_PollEvent(&ev) != 0) {
    if (ev.type == SDL_JOYDEVICEREMOVED && ev.jdevice.which == instance_id_) {
      close();
      event_ = "joystick removed";
    }
  }
  if (joystick_ != nullptr && SDL_JoystickGetAttached(as_sdl(joystick_)) == SDL_FALSE) {
    close();
    event_ = "joystick removed";
  }
  if (joystick_ == nullptr) try_open();

  JoystickSample s;
  if (joystick_ == nullptr) return s;
  SDL_Joystick* j = as_sdl(joystick_);
  s.connected = true;
  const char* name = SDL_JoystickName(j);
  s.name = name != nullptr ? name : "";
  const int axes = SDL_JoystickNumAxes(j);
  for (int a = 0; a < axes; ++a) s.axes.push_back(SDL_JoystickGetAxis(j, a));
  const int buttons = SDL_JoystickNumButtons(j);
  for (int b = 0; b < buttons; ++b) s.buttons.push_back(SDL_JoystickGetButton(j, b) != 0);
  return s;
}

std::string SdlJoystick::take_event() { return std::exchange(event_, {}); }

}  // namespace skytrack::gcs
