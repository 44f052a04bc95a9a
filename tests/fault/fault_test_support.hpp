// Drives a DirectionInjector as the SocketCAN program does, on simulated time: frames arrive at
// given times, and everything due is popped at exactly its due time.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "can/frame.hpp"
#include "fault/injector.hpp"

namespace adrc::test {

inline constexpr std::int64_t kMs = 1'000'000;
inline constexpr std::int64_t kUs = 1'000;

struct Arrival {
  std::int64_t t_ns = 0;
  can::Frame frame;
};

struct Departure {
  std::int64_t t_ns = 0;
  can::Frame frame;
  fault::Origin origin = fault::Origin::original;
};

inline can::Frame frame_with(std::uint32_t id, std::uint32_t counter, bool extended = false,
                             std::uint8_t len = 8) {
  can::Frame f;
  f.id = id;
  f.extended = extended;
  f.len = len;
  for (std::uint8_t i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(counter >> (8 * (i % 4)));
  return f;
}

// Frames of `id` every `period_ns` from t = 0, `n` of them, counter in the first 4 bytes.
inline std::vector<Arrival> periodic(std::uint32_t id, std::int64_t period_ns, std::uint32_t n,
                                     std::int64_t start_ns = 0) {
  std::vector<Arrival> a;
  a.reserve(n);
  for (std::uint32_t k = 0; k < n; ++k) a.push_back({start_ns + k * period_ns, frame_with(id, k)});
  return a;
}

// The counter a frame of frame_with() carries.
inline std::uint32_t counter_of(const can::Frame& f) {
  return std::uint32_t{f.data[0]} | std::uint32_t{f.data[1]} << 8 | std::uint32_t{f.data[2]} << 16 |
         std::uint32_t{f.data[3]} << 24;
}

// Pops everything due up to and including `until_ns`, each at its due time.
inline void drain_until(fault::DirectionInjector& d, std::int64_t until_ns,
                        std::vector<Departure>& out) {
  for (int guard = 0; guard < 10'000'000; ++guard) {
    const std::int64_t next = d.next_due_ns();
    if (next > until_ns) return;
    can::Frame f;
    fault::Origin o{};
    bool any = false;
    while (d.pop_due(next, f, &o)) {
      out.push_back({next, f, o});
      any = true;
    }
    if (!any && d.next_due_ns() == next) {
      ADD_FAILURE() << "next_due_ns() = " << next << " but pop_due() hands out nothing";
      return;
    }
  }
  ADD_FAILURE() << "drain_until did not finish";
}

// Feeds `in` (sorted by time), popping what is due before each arrival, then drains until
// `end_ns`.
inline std::vector<Departure> run(fault::DirectionInjector& d, const std::vector<Arrival>& in,
                                  std::int64_t end_ns) {
  std::vector<Departure> out;
  for (const Arrival& a : in) {
    drain_until(d, a.t_ns, out);
    d.receive(a.frame, a.t_ns);
    drain_until(d, a.t_ns, out);
  }
  drain_until(d, end_ns, out);
  return out;
}

inline fault::FaultPlan plan_of(fault::Rule rule, std::uint64_t seed = 1) {
  fault::FaultPlan p;
  p.seed = seed;
  p.rules.push_back(std::move(rule));
  return p;
}

inline fault::Rule rule_to_plant() {
  fault::Rule r;
  r.directions = fault::Directions::to_plant;
  return r;
}

// seen == forwarded + dropped + absorbed + queue_full + pending originals; sent == the sum of
// what left, by origin.
inline void expect_conservation(const fault::DirectionInjector& d) {
  const fault::DirectionCounters& c = d.counters();
  EXPECT_EQ(c.seen, c.forwarded + c.dropped + c.absorbed + c.queue_full + d.pending_originals());
  EXPECT_EQ(c.sent, c.forwarded + c.duplicates_sent + c.injected_sent);
}

}  // namespace adrc::test
