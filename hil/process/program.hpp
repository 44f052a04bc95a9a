// What the two HIL programs' mains share, so that each main only wires: the RT thread's
// configuration, the wait for its end (a signal, the loop finishing, or a duration), and the
// log folder. Not RT-safe.
#pragma once

#include <optional>
#include <string>

#include "rt/rt_thread.hpp"
#include "rt/stop_signals.hpp"

namespace adrc::hil {

// name (<= 15 characters), SCHED_FIFO priority (0 = none), optional CPU; mlockall, stack
// prefault and cpu_dma_latency on (each falls back with a report if refused).
rt::RtThreadConfig rt_thread_config(const std::string& name, int priority, std::optional<int> cpu);

// Waits until the thread's body returns ("finished"), a signal comes (its name; the thread is
// then asked to stop), or duration_s > 0 has passed ("duration"; the thread is asked to stop).
// Returns why it ended; the thread has not been joined yet.
std::string wait_for_end(rt::RtThread& thread, rt::StopSignals& signals, double duration_s);

// Creates the folder (and parents); throws std::runtime_error naming it when it cannot.
void make_log_dir(const std::string& dir);

}  // namespace adrc::hil
