#include "can/dronecan_node.hpp"

#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <utility>

#include "common/monotonic_clock.hpp"

namespace adrc::can {
namespace {

namespace dc = dronecan;

constexpr std::uint64_t kNodeStatusPeriodUs =
    std::uint64_t{dc::NodeStatus::kMaxBroadcastPeriodMs} * 1000;

void check(const DronecanNodeOptions& o) {
  if (o.node_id > dc::kMaxNodeId) {
    throw std::invalid_argument("node ID " + std::to_string(o.node_id) +
                                " outside 0..127 (0: anonymous)");
  }
  if (o.name.size() > 80) {
    throw std::invalid_argument("node name '" + o.name + "' is " + std::to_string(o.name.size()) +
                                " bytes; at most 80");
  }
  if (o.node_status_priority > dc::kMaxPriority || o.service_priority > dc::kMaxPriority) {
    throw std::invalid_argument("priority above 31");
  }
}

dc::ServiceClientConfig client_config(const DronecanNodeOptions& o, std::uint8_t node_id) {
  return dc::ServiceClientConfig{node_id, o.service_timeout_us, o.service_attempts,
                                 o.service_priority};
}

Options socket_options(const DronecanNodeOptions& o) {
  Options s;
  s.filters = o.filters;
  return s;
}

}  // namespace

DronecanNode::DronecanNode(const DronecanNodeOptions& options)
    : options_((check(options), options)),
      socket_(Socket::open(options.iface, socket_options(options))),
      started_us_(now_us()),
      next_node_status_us_(started_us_ + options.first_node_status_delay_us),
      rx_(dc::ReassemblerConfig{dc::accept_node_types, 2'000'000, options.node_id}) {
  if (options.node_id != 0) {
    node_id_ = options.node_id;
    client_.emplace(client_config(options_, node_id_));
  }
  if (options.serve_node_info) server_.add<dc::GetNodeInfo>(&DronecanNode::serve_node_info, this);
}

DronecanNode::~DronecanNode() = default;

void DronecanNode::set_node_id(std::uint8_t node_id) {
  if (node_id_ != 0) {
    throw std::logic_error("set_node_id: the node has node ID " + std::to_string(node_id_));
  }
  if (node_id == 0 || node_id > dc::kMaxNodeId) {
    throw std::invalid_argument("set_node_id: " + std::to_string(node_id) + " outside 1..127");
  }
  node_id_ = node_id;
  rx_.set_local_node_id(node_id);
  client_.emplace(client_config(options_, node_id_));
  next_node_status_us_ = now_us();
}

std::uint64_t DronecanNode::now_us() noexcept {
  return static_cast<std::uint64_t>(monotonic_now_ns()) / 1000;
}

std::uint32_t DronecanNode::uptime_sec() const noexcept {
  return static_cast<std::uint32_t>((now_us() - started_us_) / 1'000'000);
}

void DronecanNode::set_status(std::uint8_t health, std::uint8_t mode,
                              std::uint16_t vendor_code) noexcept {
  options_.health = health;
  options_.mode = mode;
  options_.vendor_specific_status_code = vendor_code;
}

void DronecanNode::on_transfer(std::function<void(const dc::RxTransfer&)> handler) {
  on_transfer_ = std::move(handler);
}

bool DronecanNode::send(const Frame& frame) noexcept {
  if (socket_.send(frame) != SendStatus::ok) {
    ++counters_.send_failures;
    return false;
  }
  ++counters_.frames_sent;
  return true;
}

bool DronecanNode::send(const dc::TxFrames& frames) noexcept {
  bool ok = true;
  for (const Frame& f : frames.view()) ok = send(f) && ok;
  return ok;
}

bool DronecanNode::serve_node_info(void* self, const dc::GetNodeInfo::Request&,
                                   const dc::RxTransfer&, dc::GetNodeInfo::Response& out) noexcept {
  auto* node = static_cast<DronecanNode*>(self);
  const DronecanNodeOptions& o = node->options_;
  out.status.uptime_sec = node->uptime_sec();
  out.status.health = o.health;
  out.status.mode = o.mode;
  out.status.vendor_specific_status_code = o.vendor_specific_status_code;
  out.software_version = o.software_version;
  out.hardware_version = o.hardware_version;
  out.hardware_version.unique_id = o.unique_id;
  out.name.assign(o.name);
  return true;
}

int DronecanNode::call(std::uint16_t service_type_id, std::uint64_t signature,
                       std::uint8_t server_node, std::span<const std::uint8_t> payload,
                       ResponseHandler done) {
  if (!client_) return -1;
  dc::TxFrames tx;
  const int h = client_->request(now_us(), service_type_id, signature, server_node, payload, tx);
  if (h < 0) return -1;
  pending_[static_cast<std::size_t>(h)] = std::move(done);
  send(tx);
  return h;
}

const dc::ServiceClientCounters* DronecanNode::client_counters() const noexcept {
  return client_ ? &client_->counters() : nullptr;
}

std::uint64_t DronecanNode::call_budget_us() const noexcept {
  return options_.service_timeout_us * (options_.service_attempts + 1u);
}

std::string DronecanNode::timeout_text(const dc::ServiceEvent& ev) const {
  return "no answer from node " + std::to_string(ev.server_node) + " after " +
         std::to_string(ev.attempts) + " attempt(s) of " +
         std::to_string(options_.service_timeout_us / 1000) + " ms";
}

void DronecanNode::handle(const dc::RxTransfer& t) {
  if (t.kind == dc::TransferKind::service_response && client_) {
    if (const auto ev = client_->on_transfer(t)) {
      ResponseHandler done = std::exchange(pending_[static_cast<std::size_t>(ev->handle)], {});
      if (done) done(*ev);
    }
  } else if (t.kind == dc::TransferKind::service_request && node_id_ != 0) {
    dc::TxFrames tx;
    if (server_.handle(t, node_id_, tx) == dc::ServeStatus::responded) send(tx);
  } else if (t.kind == dc::TransferKind::message && !t.anonymous &&
             t.data_type_id == dc::NodeStatus::kDataTypeId && node_id_ != 0 &&
             t.source_node == node_id_) {
    ++counters_.id_conflicts;  // our own frames are not looped back to this socket
  }
  if (on_transfer_) on_transfer_(t);
}

void DronecanNode::send_due() {
  const std::uint64_t now = now_us();
  if (client_) {
    dc::TxFrames tx;
    while (const auto ev = client_->poll(now, tx)) {
      if (ev->kind == dc::ServiceEvent::Kind::retransmitted) {
        send(tx);
        continue;
      }
      ResponseHandler done = std::exchange(pending_[static_cast<std::size_t>(ev->handle)], {});
      if (done) done(*ev);
    }
  }
  if (node_id_ != 0 && options_.send_node_status && now >= next_node_status_us_) {
    dc::NodeStatus ns;
    ns.uptime_sec = uptime_sec();
    ns.health = options_.health;
    ns.mode = options_.mode;
    ns.vendor_specific_status_code = options_.vendor_specific_status_code;
    if (broadcast(ns, options_.node_status_priority)) ++counters_.node_statuses_sent;
    next_node_status_us_ += kNodeStatusPeriodUs;
    if (next_node_status_us_ <= now) next_node_status_us_ = now + kNodeStatusPeriodUs;
  }
}

void DronecanNode::spin_once(std::uint64_t max_wait_us) {
  send_due();
  std::uint64_t wait = max_wait_us;
  const std::uint64_t now = now_us();
  if (node_id_ != 0 && options_.send_node_status) {
    wait = std::min(wait, next_node_status_us_ > now ? next_node_status_us_ - now : 0);
  }
  if (client_) {
    if (const auto d = client_->next_deadline_us()) wait = std::min(wait, *d > now ? *d - now : 0);
  }
  Frame f;
  const RecvResult r = socket_.receive(f, static_cast<std::int64_t>(wait) * 1000);
  switch (r.status) {
    case RecvStatus::frame: {
      ++counters_.frames_received;
      dc::RxTransfer t;
      if (rx_.accept(f, now_us(), t) == dc::RxStatus::complete) handle(t);
      break;
    }
    case RecvStatus::error_frame:
      ++counters_.error_frames;
      break;
    case RecvStatus::timeout:
      break;
    case RecvStatus::error:
      throw std::runtime_error("CAN interface " + options_.iface +
                               ": receive failed: " + std::strerror(r.errno_value));
  }
  send_due();
}

bool DronecanNode::spin_until(const std::function<bool()>& done, std::uint64_t timeout_us) {
  const std::uint64_t deadline = now_us() + timeout_us;
  while (!done()) {
    const std::uint64_t now = now_us();
    if (now >= deadline) return false;
    spin_once(std::min<std::uint64_t>(deadline - now, 50'000));
  }
  return true;
}

void DronecanNode::spin_for(std::uint64_t duration_us) {
  (void)spin_until([] { return false; }, duration_us);
}

}  // namespace adrc::can
