// Joysticks and game controllers through SDL2's joystick subsystem (no window needed): the
// devices present, one opened by index or name, hot-plug (a device that goes away is closed and
// opened again when it comes back), its raw axes and buttons.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

struct _SDL_Joystick;

namespace heliflex::stick {

struct DeviceInfo {
  int index = 0;
  std::string name;
  int axes = 0, buttons = 0;
};

class Devices {
 public:
  Devices();  // std::runtime_error if SDL's joystick subsystem cannot start
  ~Devices();
  Devices(const Devices&) = delete;
  Devices& operator=(const Devices&) = delete;

  std::vector<DeviceInfo> list() const;
  // Which device to fly: an index ("0") or a part of its name ("Thrustmaster"). Opened now if
  // present, else when it is plugged in.
  void want(const std::string& which) { want_ = which; }
  // Handles SDL's events (hot-plug) and refreshes the opened device's state; true while one is
  // open. `changed` tells of a device opened or lost in this call (its name, or "").
  bool poll(std::string& changed);
  const std::string& name() const { return name_; }
  // Raw axes in [-1, 1] and buttons of the open device.
  void read(std::vector<double>& axes, std::vector<std::uint8_t>& buttons) const;

 private:
  int find() const;  // index of the wanted device, -1 if absent
  std::string want_ = "0";
  _SDL_Joystick* joy_ = nullptr;
  std::string name_;
};

}  // namespace heliflex::stick
