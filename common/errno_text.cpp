#include "common/errno_text.hpp"

#include <system_error>

namespace adrc {

std::string errno_text(int error) {
  return std::system_category().message(error);
}

std::string errno_text(const char* call, int error) {
  return std::string(call) + ": " + errno_text(error);
}

}  // namespace adrc
