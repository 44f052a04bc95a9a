// How a HIL run is paced, one enum from the command line to every loop:
//   realtime  the wall clock paces the run: the plant steps on a timer, the controller answers
//             each IMU sample as it comes, silence is a failsafe after a few periods;
//   lockstep  sample by sample: the plant sends sample k and steps only once the command that
//             answers it has arrived, so the run does not depend on timing (hil/node/lockstep.hpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace adrc::hil {

enum class RunMode : std::uint8_t { realtime, lockstep };

// "realtime", "lockstep". RT-safe.
constexpr const char* to_string(RunMode mode) noexcept {
  return mode == RunMode::lockstep ? "lockstep" : "realtime";
}

// The mode of a name, nullopt for anything else. RT-safe.
constexpr std::optional<RunMode> run_mode_from(std::string_view name) noexcept {
  if (name == "realtime") return RunMode::realtime;
  if (name == "lockstep") return RunMode::lockstep;
  return std::nullopt;
}

}  // namespace adrc::hil
