#include "fault/injector.hpp"

#include <algorithm>
#include <cmath>

#include "fault/corrupt.hpp"

namespace adrc::fault {

namespace {

std::int64_t to_ns(double s) noexcept {
  if (!(s < 9.2e9)) return kNever;  // infinity (an open window)
  return static_cast<std::int64_t>(std::llround(s * 1e9));
}

// Random streams of one rule in one direction: one per fault, so that what one fault draws does
// not depend on the others.
enum Stream : std::uint64_t { kDrop, kCorrupt, kDelay, kDuplicate, kReorder, kBabble, kStreams };

std::uint64_t stream_of(std::size_t rule, Direction d, Stream s) noexcept {
  return (rule * kDirections + static_cast<std::uint64_t>(d)) * kStreams + s;
}

// Min-heap on (release time, arrival sequence).
struct Later {
  template <class I>
  bool operator()(const I& a, const I& b) const noexcept {
    return a.release_ns != b.release_ns ? a.release_ns > b.release_ns : a.seq > b.seq;
  }
};

}  // namespace

DirectionInjector::RuleState::RuleState(const Rule& r, std::size_t i, std::uint64_t seed,
                                        Direction d)
    : rule(r),
      index(i),
      start_ns(to_ns(r.start_s)),
      end_ns(to_ns(r.end_s)),
      rng_drop(seed, stream_of(i, d, kDrop)),
      rng_corrupt(seed, stream_of(i, d, kCorrupt)),
      rng_delay(seed, stream_of(i, d, kDelay)),
      rng_duplicate(seed, stream_of(i, d, kDuplicate)),
      rng_reorder(seed, stream_of(i, d, kReorder)),
      rng_babble(seed, stream_of(i, d, kBabble)) {
  if (r.delay) {
    delay_ns = to_ns(r.delay->delay_s);
    jitter_ns = to_ns(r.delay->jitter_s);
  }
  if (r.duplicate) gap_ns = to_ns(r.duplicate->gap_s);
  if (r.reorder) hold_ns = to_ns(r.reorder->max_hold_s);
  if (r.stuck) period_ns = to_ns(r.stuck->period_s);
  if (r.babble) {
    period_ns = std::max<std::int64_t>(1, to_ns(1.0 / r.babble->frames_per_second()));
    babble_next_ns = start_ns;
  }
}

DirectionInjector::DirectionInjector(const FaultPlan& plan, Direction direction)
    : direction_(direction) {
  plan.validate();
  capacity_ = plan.queue_frames;
  // Room for the held frames too: moving one into the queue never fails.
  heap_.reserve(capacity_ + kHeldMax);
  rule_counters_.resize(plan.rules.size());
  for (std::size_t i = 0; i < plan.rules.size(); ++i) {
    if (includes(plan.rules[i].directions, direction)) {
      rules_.emplace_back(plan.rules[i], i, plan.seed, direction);
    }
  }
}

bool DirectionInjector::push(const Item& item) noexcept {
  if (heap_.size() >= capacity_) return false;
  heap_.push_back(item);
  std::push_heap(heap_.begin(), heap_.end(), Later{});
  return true;
}

DirectionInjector::StuckOutcome DirectionInjector::apply_stuck(RuleState& r, can::Frame& frame,
                                                               std::int64_t t_ns) noexcept {
  RuleCounters& rc = rule_counters_[r.index];
  Capture* free_slot = nullptr;
  for (Capture& c : r.captures) {
    if (!c.used) {
      if (free_slot == nullptr) free_slot = &c;
      continue;
    }
    if (c.frame.id != frame.id || c.frame.extended != frame.extended) continue;
    ++rc.stuck;
    if (r.rule.stuck->mode == Stuck::Mode::repeat) return StuckOutcome::absorbed;
    frame = c.frame;
    return StuckOutcome::frozen;
  }
  if (free_slot != nullptr) {  // the first frame of this ID: kept, and sent on as it is
    free_slot->used = true;
    free_slot->frame = frame;
    if (r.rule.stuck->mode == Stuck::Mode::repeat) free_slot->next_ns = t_ns + r.period_ns;
  }
  return StuckOutcome::passed;
}

void DirectionInjector::receive(const can::Frame& frame, std::int64_t t_ns) noexcept {
  ++counters_.seen;
  Item item{frame, t_ns, seq_++, Origin::original, arrivals_++};
  bool delayed = false;
  bool corrupted = false;
  bool frozen = false;
  RuleCounters* hold_by = nullptr;  // the first rule that holds the frame back
  std::uint32_t distance = 0;
  std::int64_t hold_ns = 0;
  std::uint32_t copies = 0;
  std::int64_t gap_ns = 0;

  for (RuleState& r : rules_) {
    const Rule& rule = r.rule;
    if (rule.babble || !rule.match.matches(frame)) continue;
    RuleCounters& rc = rule_counters_[r.index];
    ++rc.seen;
    if (!active(r, t_ns)) continue;
    ++rc.active;

    if (rule.stuck) {
      const StuckOutcome s = apply_stuck(r, item.frame, t_ns);
      if (s == StuckOutcome::absorbed) {
        ++counters_.absorbed;
        return;
      }
      frozen = frozen || s == StuckOutcome::frozen;
    }
    if (rule.drop) {
      const Drop& d = *rule.drop;
      const bool lost = r.rng_drop.bernoulli(r.in_burst ? d.burst_loss : d.probability);
      if (d.p_enter_burst > 0.0) {
        r.in_burst = r.in_burst ? !r.rng_drop.bernoulli(d.p_exit_burst)
                                : r.rng_drop.bernoulli(d.p_enter_burst);
      }
      if (lost) {
        ++rc.dropped;
        ++counters_.dropped;
        return;
      }
    }
    if (rule.corrupt && r.rng_corrupt.bernoulli(rule.corrupt->probability)) {
      if (corrupt_frame(item.frame, *rule.corrupt, r.rng_corrupt)) {
        ++rc.corrupted;
        corrupted = true;
      } else {
        ++rc.not_corruptible;
      }
    }
    if (rule.delay && r.rng_delay.bernoulli(rule.delay->probability)) {
      std::int64_t d_ns = r.delay_ns;
      if (r.jitter_ns > 0) {
        d_ns += std::llround((2.0 * r.rng_delay.uniform() - 1.0) * static_cast<double>(r.jitter_ns));
      }
      std::int64_t release = item.release_ns + std::max<std::int64_t>(d_ns, 0);
      if (rule.delay->keep_order) release = std::max(release, r.last_release_ns);
      r.last_release_ns = release;
      if (release > item.release_ns) {
        ++rc.delayed;
        delayed = true;
      }
      item.release_ns = release;
    }
    if (rule.duplicate && r.rng_duplicate.bernoulli(rule.duplicate->probability)) {
      copies = std::max(copies, rule.duplicate->copies);
      gap_ns = std::max(gap_ns, r.gap_ns);
      rc.duplicated += rule.duplicate->copies;
    }
    if (rule.reorder && r.rng_reorder.bernoulli(rule.reorder->probability) && hold_by == nullptr) {
      hold_by = &rc;
      distance = rule.reorder->distance;
      hold_ns = r.hold_ns;
    }
  }
  if (delayed) ++counters_.delayed;
  if (corrupted) ++counters_.corrupted;
  if (frozen) ++counters_.stuck;

  bool placed = false;
  if (hold_by != nullptr && held_count_ < kHeldMax) {
    for (Held& h : held_) {
      if (h.used) continue;
      h = Held{item, distance, item.release_ns + hold_ns, true};
      ++held_count_;
      ++hold_by->reordered;
      ++counters_.reordered;
      ++pending_originals_;
      placed = true;
      break;
    }
  }
  if (!placed) {
    if (push(item)) {
      ++pending_originals_;
    } else {
      ++counters_.queue_full;
      return;  // no copies of a frame that was lost
    }
  }
  for (std::uint32_t k = 1; k <= copies; ++k) {
    Item copy = item;
    copy.release_ns = item.release_ns + k * gap_ns;
    copy.seq = seq_++;
    copy.origin = Origin::duplicate;
    if (!push(copy)) ++counters_.queue_full_extra;
  }
}

void DirectionInjector::release_held_after_original(std::uint64_t arrival,
                                                    std::int64_t release_ns) noexcept {
  if (held_count_ == 0) return;
  for (Held& h : held_) {
    if (!h.used || arrival < h.item.arrival || --h.remaining > 0) continue;
    h.used = false;
    --held_count_;
    h.item.release_ns = std::max(h.item.release_ns, release_ns);
    h.item.seq = seq_++;
    heap_.push_back(h.item);  // within the reserved room (see the constructor)
    std::push_heap(heap_.begin(), heap_.end(), Later{});
  }
}

void DirectionInjector::release_expired_held(std::int64_t now_ns) noexcept {
  if (held_count_ == 0) return;
  for (Held& h : held_) {
    if (!h.used || h.deadline_ns > now_ns) continue;
    h.used = false;
    --held_count_;
    h.item.release_ns = h.deadline_ns;
    h.item.seq = seq_++;
    heap_.push_back(h.item);
    std::push_heap(heap_.begin(), heap_.end(), Later{});
  }
}

void DirectionInjector::emit(RuleState& r, std::int64_t& next_ns, std::int64_t now_ns,
                             const can::Frame& frame) noexcept {
  RuleCounters& rc = rule_counters_[r.index];
  if (push(Item{frame, next_ns, seq_++, Origin::injected, 0})) {
    ++rc.injected;
  } else {
    ++counters_.queue_full_extra;
  }
  next_ns += r.period_ns;
  // A caller more than a period late (a stalled process) gets no burst to catch up: the periods
  // that cannot be kept are skipped and counted.
  if (next_ns < now_ns - r.period_ns) {
    const std::int64_t k = (now_ns - next_ns) / r.period_ns;
    next_ns += k * r.period_ns;
    rc.skipped += static_cast<std::uint64_t>(k);
  }
}

void DirectionInjector::generate_sources(std::int64_t now_ns) noexcept {
  for (RuleState& r : rules_) {
    if (r.rule.babble) {
      if (r.babble_next_ns > now_ns || r.babble_next_ns >= r.end_ns) continue;
      can::Frame f = r.rule.babble->frame;
      switch (r.rule.babble->pattern) {
        case Babble::Pattern::fixed:
          break;
        case Babble::Pattern::counter:
          if (f.len > 0 && !f.rtr) f.data[0] = r.babble_counter++;
          break;
        case Babble::Pattern::random:
          for (std::size_t i = 0; !f.rtr && i < f.len; ++i) {
            f.data[i] = static_cast<std::uint8_t>(r.rng_babble.next_u32());
          }
          break;
      }
      emit(r, r.babble_next_ns, now_ns, f);
    } else if (r.rule.stuck && r.rule.stuck->mode == Stuck::Mode::repeat) {
      for (Capture& c : r.captures) {
        if (!c.used || c.next_ns > now_ns || c.next_ns >= r.end_ns) continue;
        emit(r, c.next_ns, now_ns, c.frame);
      }
    }
  }
}

bool DirectionInjector::pop_due(std::int64_t now_ns, can::Frame& out, Origin* origin) noexcept {
  release_expired_held(now_ns);
  generate_sources(now_ns);
  if (heap_.empty() || heap_.front().release_ns > now_ns) return false;
  std::pop_heap(heap_.begin(), heap_.end(), Later{});
  const Item item = heap_.back();
  heap_.pop_back();
  out = item.frame;
  if (origin != nullptr) *origin = item.origin;
  ++counters_.sent;
  switch (item.origin) {
    case Origin::original:
      ++counters_.forwarded;
      --pending_originals_;
      release_held_after_original(item.arrival, item.release_ns);
      break;
    case Origin::duplicate:
      ++counters_.duplicates_sent;
      break;
    case Origin::injected:
      ++counters_.injected_sent;
      break;
  }
  return true;
}

std::int64_t DirectionInjector::next_due_ns() const noexcept {
  std::int64_t next = heap_.empty() ? kNever : heap_.front().release_ns;
  if (held_count_ > 0) {
    for (const Held& h : held_) {
      if (h.used) next = std::min(next, h.deadline_ns);
    }
  }
  for (const RuleState& r : rules_) {
    if (r.rule.babble && r.babble_next_ns < r.end_ns) next = std::min(next, r.babble_next_ns);
    if (r.rule.stuck && r.rule.stuck->mode == Stuck::Mode::repeat) {
      for (const Capture& c : r.captures) {
        if (c.used && c.next_ns < r.end_ns) next = std::min(next, c.next_ns);
      }
    }
  }
  return next;
}

Injector::Injector(const FaultPlan& plan)
    : plan_(plan),
      dirs_{DirectionInjector(plan_, Direction::to_plant),
            DirectionInjector(plan_, Direction::to_controller)} {}

std::int64_t Injector::next_due_ns() const noexcept {
  return std::min(dirs_[0].next_due_ns(), dirs_[1].next_due_ns());
}

}  // namespace adrc::fault
