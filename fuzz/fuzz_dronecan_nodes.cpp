// Fuzzes the node-level state machines of the DroneCAN core with any sequence of events: the
// node-ID allocator (requests of any stage, length and order, NodeStatus, identification
// answers), the allocatee (any Allocation message, anonymous or not), the service client
// (requests, responses of any service / source / transfer ID, timeouts) and server (any request
// payload).
// Invariants: the allocator hands out only 1..125, never its own ID, never one ID to two unique
// IDs and always the same ID to one unique ID; its follow-ups carry 6 or 12 bytes and node ID 0;
// the table stays consistent; the allocatee sends only anonymous single frames with the next
// slice of its unique ID; the client's calls are all accounted for.
#include <cstdint>
#include <cstring>
#include <map>
#include <set>

#include "can/dronecan/node_id_allocatee.hpp"
#include "can/dronecan/node_id_allocator.hpp"
#include "can/dronecan/param.hpp"
#include "can/dronecan/protocol_types.hpp"
#include "can/dronecan/service.hpp"
#include "fuzz_input.hpp"

namespace dc = adrc::can::dronecan;

namespace {

constexpr std::uint8_t kLocal = 10;

class Bytes {
 public:
  Bytes(const std::uint8_t* d, std::size_t n) : d_(d), n_(n) {}
  bool more() const { return pos_ < n_; }
  std::uint8_t next() { return pos_ < n_ ? d_[pos_++] : 0; }
  std::span<const std::uint8_t> take(std::size_t n) {
    const std::size_t k = std::min(n, n_ - pos_);
    const std::span<const std::uint8_t> s(d_ + pos_, k);
    pos_ += k;
    return s;
  }

 private:
  const std::uint8_t* d_;
  std::size_t n_;
  std::size_t pos_ = 0;
};

dc::UniqueId uid_from(Bytes& in) {
  dc::UniqueId u{};
  const auto s = in.take(u.size());
  std::copy(s.begin(), s.end(), u.begin());
  return u;
}

bool handler(void*, const dc::GetSet::Request& req, const dc::RxTransfer&,
             dc::GetSet::Response& resp) noexcept {
  resp.value = req.value;
  resp.name = req.name;
  return (req.index & 1) == 0;
}

void check_table(const dc::AllocationTable& t) {
  std::set<std::uint8_t> ids;
  std::set<dc::UniqueId> uids;
  for (const dc::AllocationEntry& e : t.entries()) {
    ADRC_FUZZ_CHECK(e.node_id >= 1 && e.node_id <= dc::kMaxNodeId && e.node_id != kLocal);
    ADRC_FUZZ_CHECK(ids.insert(e.node_id).second);
    const bool zero = e.unique_id == dc::UniqueId{};
    if (e.origin != dc::AllocationEntry::Origin::mock && !zero) {
      ADRC_FUZZ_CHECK(uids.insert(e.unique_id).second);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  dc::NodeIdAllocator allocator(dc::AllocatorConfig{kLocal}, {}, nullptr);
  const dc::UniqueId own = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
  dc::NodeIdAllocatee allocatee(dc::AllocateeConfig{own, 0, 30, size});
  dc::ServiceClient client(dc::ServiceClientConfig{kLocal, 10'000, 3, 24});
  dc::ServiceServer server;
  server.add<dc::GetSet>(&handler, nullptr);
  std::map<dc::UniqueId, std::uint8_t> given;  // what the allocator answered so far
  std::uint64_t t = 0;
  allocatee.start(t);

  while (in.more()) {
    const std::uint8_t op = in.next();
    t += std::uint64_t{in.next()} * 4'000;  // up to ~1 s per step
    switch (op % 8) {
      case 0: {  // an Allocation into the allocator
        const std::uint8_t flags = in.next();
        dc::Allocation msg;
        msg.node_id = in.next() & 0x7F;
        msg.first_part_of_unique_id = (flags & 2) != 0;
        msg.unique_id.assign(in.take(in.next() % 17));
        const bool anonymous = (flags & 1) != 0;
        const dc::AllocatorAction a = allocator.on_allocation(msg, anonymous, anonymous ? 0 : 5, t);
        if (!anonymous) ADRC_FUZZ_CHECK(a.kind == dc::AllocatorAction::Kind::none);
        if (a.kind == dc::AllocatorAction::Kind::followup) {
          ADRC_FUZZ_CHECK(a.response.node_id == 0);
          ADRC_FUZZ_CHECK(a.response.unique_id.len == 6 || a.response.unique_id.len == 12);
        }
        if (a.kind == dc::AllocatorAction::Kind::allocated) {
          const std::uint8_t id = a.response.node_id;
          ADRC_FUZZ_CHECK(id >= 1 && id <= dc::kMaxDynamicNodeId && id != kLocal);
          ADRC_FUZZ_CHECK(a.response.unique_id.len == dc::kUniqueIdLength);
          dc::UniqueId uid{};
          std::copy(a.response.unique_id.data.begin(), a.response.unique_id.data.end(), uid.begin());
          const bool zero = uid == dc::UniqueId{};
          if (!zero) {
            const auto [it, inserted] = given.emplace(uid, id);
            ADRC_FUZZ_CHECK(it->second == id);  // the same ID for the same unique ID
            for (const auto& [other, other_id] : given) {
              if (other != uid) ADRC_FUZZ_CHECK(other_id != id);  // never one ID twice
            }
          }
        }
        check_table(allocator.table());
        break;
      }
      case 1:
        allocator.on_node_status(in.next());
        check_table(allocator.table());
        break;
      case 2:
        if (const auto id = allocator.next_node_to_identify()) {
          if (in.next() & 1) {
            allocator.on_node_info(*id, uid_from(in));
          } else {
            allocator.on_node_info_failed(*id);
          }
          check_table(allocator.table());
        }
        break;
      case 3: {  // an Allocation heard by the allocatee
        dc::Allocation msg;
        msg.node_id = in.next() & 0x7F;
        const std::uint8_t n = in.next() % 17;
        // Half the time a (possibly wrong) prefix of its own unique ID.
        if (in.next() & 1) {
          msg.unique_id.assign(std::span<const std::uint8_t>(own.data(), n));
          if (n > 0 && (in.next() & 3) == 0) msg.unique_id.data[n - 1] ^= 0x80;
        } else {
          msg.unique_id.assign(in.take(n));
        }
        const bool was = allocatee.allocated();
        allocatee.on_allocation(msg, (op & 0x80) != 0, t);
        if (!was && allocatee.allocated()) ADRC_FUZZ_CHECK(allocatee.node_id() != 0);
        break;
      }
      case 4:
        if (auto f = allocatee.poll(t)) {
          ADRC_FUZZ_CHECK(adrc::can::frame_is_valid(*f) && f->extended && f->len <= 8);
          const dc::CanId id = dc::parse_can_id(f->id);
          ADRC_FUZZ_CHECK(id.anonymous && id.data_type_id == dc::Allocation::kDataTypeId);
          dc::Allocation req;
          ADRC_FUZZ_CHECK(dc::decode({f->data.data(), f->len - 1u}, req) == dc::DecodeStatus::ok);
          ADRC_FUZZ_CHECK(req.unique_id.len >= 1 && req.unique_id.len <= 6);
          // A slice of its own unique ID: the first stage from the start.
          const auto v = req.unique_id.view();
          if (req.first_part_of_unique_id) {
            ADRC_FUZZ_CHECK(std::memcmp(v.data(), own.data(), v.size()) == 0);
          } else {
            ADRC_FUZZ_CHECK(std::search(own.begin(), own.end(), v.begin(), v.end()) != own.end());
          }
        }
        break;
      case 5: {  // a request from the client
        dc::TxFrames tx;
        const auto service = static_cast<std::uint16_t>(in.next() % 16);
        const std::uint8_t server_node = in.next();
        const auto payload = in.take(in.next());
        const int h = client.request(t, service, 0, server_node, payload, tx);
        if (h >= 0) {
          ADRC_FUZZ_CHECK(tx.count > 0 && server_node >= 1 && server_node <= 127);
        } else {
          ADRC_FUZZ_CHECK(tx.count == 0);
        }
        break;
      }
      case 6: {  // a response (or anything) to the client
        dc::RxTransfer r;
        r.kind = static_cast<dc::TransferKind>(in.next() % 3);
        r.data_type_id = in.next() % 16;
        r.source_node = in.next() & 0x7F;
        r.destination_node = (in.next() & 1) != 0 ? kLocal : 11;
        r.transfer_id = in.next() & 0x1F;
        r.timestamp_us = t;
        r.payload = in.take(in.next() % 16);
        if (const auto ev = client.on_transfer(r)) {
          ADRC_FUZZ_CHECK(ev->kind == dc::ServiceEvent::Kind::response);
          ADRC_FUZZ_CHECK(ev->server_node == r.source_node && ev->service_type_id == r.data_type_id);
        }
        // The same bytes as a request to the server.
        r.kind = dc::TransferKind::service_request;
        r.data_type_id = dc::GetSet::kDataTypeId;
        dc::TxFrames out;
        const dc::ServeStatus s = server.handle(r, kLocal, out);
        ADRC_FUZZ_CHECK((s == dc::ServeStatus::responded) == (out.count > 0));
        break;
      }
      default: {
        dc::TxFrames tx;
        while (const auto ev = client.poll(t, tx)) {
          ADRC_FUZZ_CHECK(ev->kind != dc::ServiceEvent::Kind::response);
          ADRC_FUZZ_CHECK((ev->kind == dc::ServiceEvent::Kind::retransmitted) == (tx.count > 0));
        }
        break;
      }
    }
    const dc::ServiceClientCounters& c = client.counters();
    ADRC_FUZZ_CHECK(client.pending() <= dc::ServiceClient::kMaxPending);
    ADRC_FUZZ_CHECK(c.requests == c.responses + c.timeouts + c.cancelled + client.pending());
  }
  return 0;
}
