#include "bench/hil/response_matcher.hpp"

#include <stdexcept>
#include <string>

#include "common/config_error.hpp"

namespace adrc::bench {

const char* to_string(MatchMode mode) noexcept {
  return mode == MatchMode::by_counter ? "counter" : "order";
}

ResponseMatcher::ResponseMatcher(MatchMode mode, std::int64_t answer_timeout_ns)
    : mode_(mode), timeout_ns_(answer_timeout_ns) {
  if (answer_timeout_ns <= 0) {
    throw ConfigError({"ResponseMatcher", "answer timeout", -1,
                       value_text(std::int64_t{answer_timeout_ns}), "> 0", "ns"});
  }
}

void ResponseMatcher::expire(std::int64_t t_ns) noexcept {
  while (pending_ > 0 && t_ns - t_ns_[head_] > timeout_ns_) {
    ++counters_.lost;
    head_ = (head_ + 1) % kSlots;
    --pending_;
  }
}

void ResponseMatcher::on_sample(std::uint8_t counter, std::int64_t t_ns) noexcept {
  ++counters_.samples;
  if (mode_ == MatchMode::by_counter) {
    if (waiting_[counter]) {
      ++counters_.lost;  // 256 samples on, its answer never came
    } else {
      ++pending_;
    }
    waiting_[counter] = true;
    t_ns_[counter] = t_ns;
    return;
  }
  expire(t_ns);
  if (pending_ == kSlots) {  // the oldest has waited 256 samples: lost
    ++counters_.lost;
    head_ = (head_ + 1) % kSlots;
    --pending_;
  }
  t_ns_[(head_ + pending_) % kSlots] = t_ns;
  ++pending_;
}

std::optional<std::int64_t> ResponseMatcher::on_answer(std::uint8_t counter,
                                                       std::int64_t t_ns) noexcept {
  std::int64_t sample_ns = 0;
  if (mode_ == MatchMode::by_counter) {
    if (!waiting_[counter]) {
      ++counters_.unmatched;
      return std::nullopt;
    }
    waiting_[counter] = false;
    --pending_;
    sample_ns = t_ns_[counter];
    if (t_ns - sample_ns > timeout_ns_) {  // it came, but too late to count as an answer
      ++counters_.lost;
      ++counters_.unmatched;
      return std::nullopt;
    }
  } else {
    expire(t_ns);
    if (pending_ == 0) {
      ++counters_.unmatched;
      return std::nullopt;
    }
    sample_ns = t_ns_[head_];
    head_ = (head_ + 1) % kSlots;
    --pending_;
  }
  ++counters_.answered;
  return t_ns - sample_ns;
}

void ResponseMatcher::finish(std::int64_t t_ns) noexcept {
  if (mode_ == MatchMode::by_order) {
    expire(t_ns);
    forgotten_ += pending_;
    pending_ = 0;
    return;
  }
  for (std::size_t c = 0; c < kSlots; ++c) {
    if (!waiting_[c]) continue;
    waiting_[c] = false;
    if (t_ns - t_ns_[c] > timeout_ns_) {
      ++counters_.lost;
    } else {
      ++forgotten_;
    }
  }
  pending_ = 0;
}

}  // namespace adrc::bench
