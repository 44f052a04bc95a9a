// The text of a system error number, for messages: "No such device". Not RT-safe (allocates).
#pragma once

#include <string>

namespace adrc {

// strerror's text of `error` (thread-safe, unlike strerror).
std::string errno_text(int error);
// "call: text", e.g. "mlockall: Cannot allocate memory".
std::string errno_text(const char* call, int error);

}  // namespace adrc
