// How a loop hands its record to the log writer (hil/log/record_log.hpp).
//   realtime  never waits: a full queue drops the record (counted by the queue, reported in the
//             summary);
//   lockstep  nothing is real-time, and a lockstep run's log must be complete (hil-run joins it
//             with the other process's row by row): a full queue makes the loop wait for the
//             writer, in 200 us sleeps up to 5 s, before it drops (counted) as in realtime.
// No allocation, no lock. RT-safe in realtime; bounded sleeps in lockstep.
#pragma once

#include <ctime>

#include "hil/node/run_mode.hpp"
#include "rt/spsc_queue.hpp"

namespace adrc::hil {

// Waits, in 200 us sleeps up to `pauses` of them, until the queue has room for one more item
// (its consumer took some). For lockstep only: bounded sleeps, no allocation, no lock.
template <class T>
void wait_for_room(const rt::SpscQueue<T>& queue, int pauses) noexcept {
  for (int i = 0; i < pauses && queue.size_approx() + 1 >= queue.capacity(); ++i) {
    timespec pause{0, 200'000};
    nanosleep(&pause, nullptr);
  }
}

template <class R>
void push_record(rt::SpscQueue<R>& queue, const R& record, RunMode mode) noexcept {
  if (mode == RunMode::lockstep) wait_for_room(queue, 25'000);  // 5 s
  queue.try_push(record);  // full: dropped and counted by the queue
}

}  // namespace adrc::hil
