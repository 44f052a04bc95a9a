#include "can/dronecan/node_id_allocatee.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace adrc::can::dronecan {
namespace {

constexpr std::uint64_t ms(std::uint32_t v) noexcept {
  return std::uint64_t{v} * 1000;
}

}  // namespace

NodeIdAllocatee::NodeIdAllocatee(const AllocateeConfig& config)
    : config_(config), rng_state_(config.seed) {
  if (config.preferred_node_id > kMaxNodeId) {
    throw std::invalid_argument("NodeIdAllocatee: preferred_node_id = " +
                                std::to_string(config.preferred_node_id) + " outside [0, 127]");
  }
  if (config.priority > kMaxPriority) {
    throw std::invalid_argument("NodeIdAllocatee: priority = " + std::to_string(config.priority) +
                                " outside [0, 31]");
  }
}

std::uint64_t NodeIdAllocatee::random_us(std::uint64_t min_us, std::uint64_t max_us) noexcept {
  // splitmix64
  std::uint64_t z = (rng_state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return min_us + z % (max_us - min_us + 1);
}

void NodeIdAllocatee::start(std::uint64_t now_us) noexcept {
  started_ = true;
  node_id_ = 0;
  followup_pending_ = false;
  request_at_us_ = now_us + random_us(ms(Allocation::kMinRequestPeriodMs),
                                      ms(Allocation::kMaxRequestPeriodMs));
}

void NodeIdAllocatee::on_allocation(const Allocation& msg, bool anonymous,
                                    std::uint64_t now_us) noexcept {
  if (!started_ || allocated()) return;
  // Rule C.
  request_at_us_ = now_us + random_us(ms(Allocation::kMinRequestPeriodMs),
                                      ms(Allocation::kMaxRequestPeriodMs));
  // Rule D.1: any Allocation message during the follow-up delay ends that follow-up.
  if (followup_pending_) {
    followup_pending_ = false;
    ++counters_.followups_abandoned;
  }
  if (anonymous) {
    ++counters_.anonymous_heard;
    return;
  }
  const std::span<const std::uint8_t> got = msg.unique_id.view();
  const bool prefix =
      !got.empty() && std::equal(got.begin(), got.end(), config_.unique_id.begin());
  if (!prefix) {
    ++counters_.mismatches;
    return;
  }
  if (got.size() == kUniqueIdLength) {
    if (msg.node_id != 0) node_id_ = msg.node_id;  // Rule E
    return;
  }
  // Rule D.
  ++counters_.prefix_matches;
  followup_pending_ = true;
  followup_offset_ = got.size();
  followup_at_us_ = now_us + random_us(ms(Allocation::kMinFollowupDelayMs),
                                       ms(Allocation::kMaxFollowupDelayMs));
}

Frame NodeIdAllocatee::request_frame(std::size_t offset) noexcept {
  Allocation req;
  req.node_id = config_.preferred_node_id;
  req.first_part_of_unique_id = offset == 0;
  const std::size_t n = std::min(Allocation::kMaxUniqueIdInRequest, kUniqueIdLength - offset);
  req.unique_id.assign(std::span<const std::uint8_t>(config_.unique_id.data() + offset, n));
  Payload p;
  const std::size_t len = *encode(req, p);  // at most 7 bytes: always encodable
  const std::span<const std::uint8_t> payload(p.data(), len);
  Frame f;
  (void)encode_anonymous_transfer(Allocation::kDataTypeId, config_.priority,
                                  anonymous_discriminator(payload), transfer_id_, payload, f);
  transfer_id_ = static_cast<std::uint8_t>((transfer_id_ + 1) % kTransferIdModulo);
  return f;
}

std::optional<Frame> NodeIdAllocatee::poll(std::uint64_t now_us) noexcept {
  if (!started_ || allocated()) return std::nullopt;
  if (followup_pending_ && now_us >= followup_at_us_) {
    followup_pending_ = false;
    ++counters_.followups;
    return request_frame(followup_offset_);
  }
  if (now_us >= request_at_us_) {  // Rule B
    request_at_us_ = now_us + random_us(ms(Allocation::kMinRequestPeriodMs),
                                        ms(Allocation::kMaxRequestPeriodMs));
    ++counters_.first_stage_requests;
    return request_frame(0);
  }
  return std::nullopt;
}

std::optional<std::uint64_t> NodeIdAllocatee::next_event_us() const noexcept {
  if (!started_ || allocated()) return std::nullopt;
  return followup_pending_ ? std::min(followup_at_us_, request_at_us_) : request_at_us_;
}

}  // namespace adrc::can::dronecan
