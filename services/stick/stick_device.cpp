#include "heliflex/stick_device.hpp"

#include <SDL2/SDL.h>

#include <algorithm>
#include <stdexcept>

namespace heliflex::stick {

Devices::Devices() {
  // Events also when no window of ours has the focus (we have none).
  SDL_SetHint(SDL_HINT_JOYSTICK_ALLOW_BACKGROUND_EVENTS, "1");
  if (SDL_InitSubSystem(SDL_INIT_JOYSTICK) != 0)
    throw std::runtime_error(std::string("SDL joystick subsystem: ") + SDL_GetError());
}

Devices::~Devices() {
  if (joy_) SDL_JoystickClose(joy_);
  SDL_QuitSubSystem(SDL_INIT_JOYSTICK);
}

std::vector<DeviceInfo> Devices::list() const {
  std::vector<DeviceInfo> out;
  for (int i = 0; i < SDL_NumJoysticks(); ++i) {
    DeviceInfo d;
    d.index = i;
    const char* n = SDL_JoystickNameForIndex(i);
    d.name = n ? n : "(unnamed)";
    if (SDL_Joystick* j = SDL_JoystickOpen(i)) {
      d.axes = SDL_JoystickNumAxes(j);
      d.buttons = SDL_JoystickNumButtons(j);
      if (j != joy_) SDL_JoystickClose(j);
    }
    out.push_back(d);
  }
  return out;
}

int Devices::find() const {
  const int n = SDL_NumJoysticks();
  const bool numeric = !want_.empty() && std::all_of(want_.begin(), want_.end(), ::isdigit);
  if (numeric) {
    const int i = std::stoi(want_);
    return i < n ? i : -1;
  }
  for (int i = 0; i < n; ++i) {
    const char* name = SDL_JoystickNameForIndex(i);
    if (name && std::string(name).find(want_) != std::string::npos) return i;
  }
  return -1;
}

bool Devices::poll(std::string& changed) {
  changed.clear();
  SDL_Event e;
  while (SDL_PollEvent(&e)) {
    if (e.type == SDL_JOYDEVICEREMOVED && joy_ && e.jdevice.which == SDL_JoystickInstanceID(joy_)) {
      SDL_JoystickClose(joy_);
      joy_ = nullptr;
      changed = name_;
      name_.clear();
    }
  }
  if (!joy_) {
    const int i = find();
    if (i >= 0 && (joy_ = SDL_JoystickOpen(i)) != nullptr) {
      const char* n = SDL_JoystickName(joy_);
      name_ = n ? n : "(unnamed)";
      changed = name_;
    }
  }
  SDL_JoystickUpdate();
  return joy_ != nullptr;
}

void Devices::read(std::vector<double>& axes, std::vector<std::uint8_t>& buttons) const {
  axes.clear();
  buttons.clear();
  if (!joy_) return;
  for (int a = 0; a < SDL_JoystickNumAxes(joy_); ++a)
    axes.push_back(std::max(-1.0, SDL_JoystickGetAxis(joy_, a) / 32767.0));
  for (int b = 0; b < SDL_JoystickNumButtons(joy_); ++b)
    buttons.push_back(SDL_JoystickGetButton(joy_, b) != 0 ? 1 : 0);
}

}  // namespace heliflex::stick
