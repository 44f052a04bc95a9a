// Fuzzes the fault injector's plan reader (sim/fault_plan_yaml) and its core (fault/): any text
// as a plan file; only ScenarioError may come out of the reader. A plan that reads is valid, its
// JSON form (hil-fault --check) reads back to the same JSON, and the injector built from it runs
// a fixed stretch of bench traffic in both directions, twice, with the same result (seeded, so
// deterministic), every frame accounted for and nothing handed out before it is due.
#include <cstdint>
#include <string>

#include "fault/injector.hpp"
#include "fuzz_input.hpp"
#include "sim/fault_plan_yaml.hpp"

namespace fault = adrc::fault;
namespace sim = adrc::sim;

namespace {

constexpr std::int64_t kStepNs = 250'000;    // a frame every 250 us per direction
constexpr std::int64_t kInputNs = 20'000'000;  // 20 ms of traffic
constexpr int kMaxPops = 20'000;               // babble at 100 kHz would never end: bounded

adrc::can::Frame frame_at(std::uint32_t k, fault::Direction d) {
  adrc::can::Frame f;
  const bool extended = k % 5 == 4;
  f.extended = extended;
  f.id = extended ? 0x0804060A : (d == fault::Direction::to_plant ? 0x0C0 : 0x080 + (k & 1));
  f.len = 8;
  for (std::uint8_t i = 0; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>(k * 31 + i);
  f.data[7] = static_cast<std::uint8_t>(0xC0 | (k & 0x1F));
  return f;
}

// Runs the traffic; returns a hash of everything that left and when.
std::uint64_t run(const fault::FaultPlan& plan) {
  fault::Injector inj(plan);
  std::uint64_t hash = 1469598103934665603ULL;
  auto mix = [&](std::uint64_t v) { hash = (hash ^ v) * 1099511628211ULL; };
  int pops = 0;
  auto drain = [&](std::int64_t now) {
    for (fault::Direction d : {fault::Direction::to_plant, fault::Direction::to_controller}) {
      adrc::can::Frame f;
      while (pops < kMaxPops && inj.direction(d).pop_due(now, f)) {
        ++pops;
        mix(static_cast<std::uint64_t>(now));
        mix(f.id);
        for (std::uint8_t i = 0; i < f.len; ++i) mix(f.data[i]);
        ADRC_FUZZ_CHECK(adrc::can::frame_is_valid(f));
      }
    }
  };
  std::uint32_t k = 0;
  for (std::int64_t t = 0; t < kInputNs; t += kStepNs, ++k) {
    // What is due before this arrival leaves first, at its own due time.
    for (std::int64_t due = inj.next_due_ns(); due <= t && pops < kMaxPops; due = inj.next_due_ns()) {
      drain(due);
    }
    for (fault::Direction d : {fault::Direction::to_plant, fault::Direction::to_controller}) {
      inj.direction(d).receive(frame_at(k, d), t);
    }
    drain(t);
  }
  for (std::int64_t due = inj.next_due_ns(); due != fault::kNever && pops < kMaxPops;
       due = inj.next_due_ns()) {
    ADRC_FUZZ_CHECK(due >= 0);
    drain(due);
  }
  for (fault::Direction d : {fault::Direction::to_plant, fault::Direction::to_controller}) {
    const fault::DirectionInjector& dir = inj.direction(d);
    const fault::DirectionCounters& c = dir.counters();
    ADRC_FUZZ_CHECK(c.seen == k);
    ADRC_FUZZ_CHECK(c.seen == c.forwarded + c.dropped + c.absorbed + c.queue_full +
                                  dir.pending_originals());
    ADRC_FUZZ_CHECK(c.sent == c.forwarded + c.duplicates_sent + c.injected_sent);
    ADRC_FUZZ_CHECK(dir.pending() <= plan.queue_frames + 64);
    mix(c.sent);
  }
  return hash;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fault::FaultPlan plan;
  try {
    plan = sim::parse_fault_plan(text, "fuzz.yaml");
  } catch (const sim::ScenarioError&) {
    return 0;
  }
  plan.validate();  // must not throw: the reader checked everything
  const std::string printed = sim::fault_plan_json(plan).dump();
  const fault::FaultPlan again = sim::parse_fault_plan(printed, "printed.json");
  ADRC_FUZZ_CHECK(sim::fault_plan_json(again).dump() == printed);
  ADRC_FUZZ_CHECK(run(plan) == run(again));
  return 0;
}
