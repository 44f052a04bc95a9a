// Services without I/O: the client's transfer IDs, response matching, timeouts and retries; the
// server's dispatch and responses; both ends together through real frames.
#include <gtest/gtest.h>

#include <vector>

#include "alloc_counter.hpp"
#include "can/dronecan/param.hpp"
#include "can/dronecan/protocol_types.hpp"
#include "can/dronecan/reassembler.hpp"
#include "can/dronecan/service.hpp"

namespace dc = adrc::can::dronecan;
using adrc::can::Frame;

namespace {

constexpr std::uint8_t kClient = 127;
constexpr std::uint8_t kServer = 42;
constexpr std::uint64_t kMs = 1000;

dc::ServiceClient make_client(std::uint64_t timeout_us = 100 * kMs, std::uint8_t attempts = 3) {
  return dc::ServiceClient(dc::ServiceClientConfig{kClient, timeout_us, attempts, 24});
}

std::uint8_t tid_of(const dc::TxFrames& tx) {
  return dc::parse_tail(tx.frames[0].data[tx.frames[0].len - 1]).transfer_id;
}

// A response transfer as the reassembler would deliver it.
dc::RxTransfer response(std::uint16_t service, std::uint8_t from, std::uint8_t to, std::uint8_t tid,
                        std::span<const std::uint8_t> payload = {}, std::uint64_t t = 0) {
  dc::RxTransfer r;
  r.timestamp_us = t;
  r.data_type_id = service;
  r.kind = dc::TransferKind::service_response;
  r.source_node = from;
  r.destination_node = to;
  r.transfer_id = tid;
  r.payload = payload;
  return r;
}

// Feeds frames into a reassembler; the last complete transfer.
std::optional<dc::RxTransfer> deliver(dc::Reassembler& rx, const dc::TxFrames& tx, std::uint64_t t) {
  std::optional<dc::RxTransfer> out;
  for (const Frame& f : tx.view()) {
    dc::RxTransfer tr;
    if (rx.accept(f, t, tr) == dc::RxStatus::complete) out = tr;
  }
  return out;
}

}  // namespace

TEST(ServiceClient, RequestsCarryTheServiceIdAndTransferIdsCountPerServiceAndServer) {
  auto c = make_client();
  dc::TxFrames tx;
  const int h0 = c.request<dc::GetNodeInfo>(0, {}, kServer, tx);
  ASSERT_GE(h0, 0);
  ASSERT_EQ(tx.count, 1u);
  const dc::CanId id = dc::parse_can_id(tx.frames[0].id);
  EXPECT_EQ(id.kind, dc::TransferKind::service_request);
  EXPECT_EQ(id.data_type_id, dc::GetNodeInfo::kDataTypeId);
  EXPECT_EQ(id.destination_node, kServer);
  EXPECT_EQ(id.source_node, kClient);
  EXPECT_EQ(id.priority, 24);
  EXPECT_EQ(tid_of(tx), 0);
  ASSERT_GE(c.request<dc::GetNodeInfo>(0, {}, kServer, tx), 0);
  EXPECT_EQ(tid_of(tx), 1);  // same service, same server: next transfer ID
  ASSERT_GE(c.request<dc::GetNodeInfo>(0, {}, 43, tx), 0);
  EXPECT_EQ(tid_of(tx), 0);  // another server: its own sequence
  ASSERT_GE(c.request<dc::RestartNode>(0, {}, kServer, tx), 0);
  EXPECT_EQ(tid_of(tx), 0);  // another service: its own sequence
  EXPECT_EQ(c.pending(), 4u);
  EXPECT_EQ(c.counters().requests, 4u);
}

TEST(ServiceClient, AResponseCompletesTheCallWhoseServiceServerAndTransferIdItMatches) {
  auto c = make_client();
  dc::TxFrames tx;
  const int a = c.request<dc::GetNodeInfo>(0, {}, kServer, tx);  // tid 0
  const int b = c.request<dc::GetNodeInfo>(0, {}, kServer, tx);  // tid 1
  const std::uint8_t payload[] = {1, 2, 3};
  // Not responses, or not for this node: ignored without counting.
  dc::RxTransfer other = response(1, kServer, 99, 0);
  EXPECT_FALSE(c.on_transfer(other));
  dc::RxTransfer req = response(1, kServer, kClient, 0);
  req.kind = dc::TransferKind::service_request;
  EXPECT_FALSE(c.on_transfer(req));
  EXPECT_EQ(c.counters().unexpected_responses, 0u);
  // Wrong transfer ID, wrong server, wrong service: unexpected.
  EXPECT_FALSE(c.on_transfer(response(1, kServer, kClient, 7)));
  EXPECT_FALSE(c.on_transfer(response(1, 43, kClient, 0)));
  EXPECT_FALSE(c.on_transfer(response(5, kServer, kClient, 0)));
  EXPECT_EQ(c.counters().unexpected_responses, 3u);
  // The answer to the second call.
  const auto ev = c.on_transfer(response(1, kServer, kClient, 1, payload, 5 * kMs));
  ASSERT_TRUE(ev);
  EXPECT_EQ(ev->handle, b);
  EXPECT_EQ(ev->kind, dc::ServiceEvent::Kind::response);
  EXPECT_EQ(ev->payload.size(), 3u);
  EXPECT_EQ(ev->elapsed_us, 5 * kMs);
  EXPECT_TRUE(c.is_pending(a));
  EXPECT_FALSE(c.is_pending(b));
  // A duplicate of that answer matches nothing any more.
  EXPECT_FALSE(c.on_transfer(response(1, kServer, kClient, 1)));
  EXPECT_EQ(c.counters().unexpected_responses, 4u);
}

TEST(ServiceClient, TimeoutsRetryWithTheNextTransferIdThenGiveUp) {
  auto c = make_client(100 * kMs, 3);
  dc::TxFrames tx;
  const int h = c.request<dc::GetNodeInfo>(0, {}, kServer, tx);
  EXPECT_EQ(c.next_deadline_us(), 100 * kMs);
  EXPECT_FALSE(c.poll(99 * kMs, tx));
  auto ev = c.poll(100 * kMs, tx);
  ASSERT_TRUE(ev);
  EXPECT_EQ(ev->kind, dc::ServiceEvent::Kind::retransmitted);
  EXPECT_EQ(ev->attempts, 2);
  ASSERT_EQ(tx.count, 1u);
  EXPECT_EQ(tid_of(tx), 1);
  EXPECT_FALSE(c.poll(100 * kMs, tx));  // nothing else due
  ev = c.poll(200 * kMs, tx);
  ASSERT_TRUE(ev);
  EXPECT_EQ(tid_of(tx), 2);
  ev = c.poll(300 * kMs, tx);
  ASSERT_TRUE(ev);
  EXPECT_EQ(ev->kind, dc::ServiceEvent::Kind::timed_out);
  EXPECT_EQ(ev->handle, h);
  EXPECT_EQ(ev->attempts, 3);
  EXPECT_EQ(tx.count, 0u);
  EXPECT_EQ(c.pending(), 0u);
  EXPECT_EQ(c.counters().retries, 2u);
  EXPECT_EQ(c.counters().timeouts, 1u);
  EXPECT_FALSE(c.next_deadline_us());
}

TEST(ServiceClient, ALateAnswerToAnEarlierAttemptStillCompletesTheCall) {
  auto c = make_client(100 * kMs, 3);
  dc::TxFrames tx;
  const int h = c.request<dc::GetNodeInfo>(0, {}, kServer, tx);  // tid 0
  ASSERT_TRUE(c.poll(100 * kMs, tx));                             // retry, tid 1
  const auto ev = c.on_transfer(response(1, kServer, kClient, 0, {}, 150 * kMs));
  ASSERT_TRUE(ev);
  EXPECT_EQ(ev->handle, h);
  EXPECT_EQ(ev->attempts, 2);
}

TEST(ServiceClient, FullTablesBadArgumentsAndCancellationAreCounted) {
  auto c = make_client();
  dc::TxFrames tx;
  for (std::size_t i = 0; i < dc::ServiceClient::kMaxPending; ++i) {
    ASSERT_GE(c.request<dc::GetNodeInfo>(0, {}, kServer, tx), 0);
  }
  EXPECT_EQ(c.request<dc::GetNodeInfo>(0, {}, kServer, tx), -1);
  EXPECT_EQ(tx.count, 0u);
  EXPECT_EQ(c.counters().table_full, 1u);
  EXPECT_TRUE(c.cancel(3));
  EXPECT_FALSE(c.cancel(3));
  EXPECT_FALSE(c.cancel(-1));
  EXPECT_FALSE(c.cancel(99));
  EXPECT_GE(c.request<dc::GetNodeInfo>(0, {}, kServer, tx), 0);  // the freed slot
  EXPECT_EQ(c.request(0, 300, 0, kServer, {}, tx), -1);          // service type above 255
  EXPECT_EQ(c.request(0, 1, 0, 0, {}, tx), -1);                  // server 0
  EXPECT_EQ(c.request(0, 1, 0, 128, {}, tx), -1);
  dc::GetSet::Request bad;
  bad.index = 9000;
  EXPECT_EQ(c.request<dc::GetSet>(0, bad, kServer, tx), -1);
  EXPECT_EQ(c.counters().encode_errors, 4u);
  EXPECT_THROW(dc::ServiceClient(dc::ServiceClientConfig{0}), std::invalid_argument);
  EXPECT_THROW(dc::ServiceClient(dc::ServiceClientConfig{1, 100}), std::invalid_argument);
  EXPECT_THROW(dc::ServiceClient(dc::ServiceClientConfig{1, 100'000, 0}), std::invalid_argument);
  EXPECT_THROW(dc::ServiceClient(dc::ServiceClientConfig{1, 100'000, 9}), std::invalid_argument);
}

namespace {

struct ParamNode {
  dc::param::Value esc_index = dc::param::Value::integer(0);
  int restarts = 0;
  static bool get_set(void* self, const dc::GetSet::Request& req, const dc::RxTransfer&,
                      dc::GetSet::Response& resp) noexcept {
    auto* n = static_cast<ParamNode*>(self);
    if (req.name.str() != "ESC_INDEX" && !(req.name.len == 0 && req.index == 0)) return true;
    if (req.value.tag != dc::param::Value::Tag::empty) n->esc_index = req.value;
    resp.value = n->esc_index;
    resp.name.assign("ESC_INDEX");
    return true;
  }
  static bool restart(void* self, const dc::RestartNode::Request& req, const dc::RxTransfer&,
                      dc::RestartNode::Response& resp) noexcept {
    resp.ok = req.magic_number == dc::RestartNode::kMagicNumber;
    static_cast<ParamNode*>(self)->restarts += resp.ok;
    return true;
  }
  static bool never(void*, const dc::ExecuteOpcode::Request&, const dc::RxTransfer&,
                    dc::ExecuteOpcode::Response&) noexcept {
    return false;
  }
};

}  // namespace

TEST(ServiceServer, AnswersWithTheRequestsTransferIdPriorityAndServiceBackToItsSource) {
  ParamNode node;
  dc::ServiceServer s;
  s.add<dc::RestartNode>(&ParamNode::restart, &node);
  dc::Reassembler rx(dc::ReassemblerConfig{dc::accept_node_types, 2'000'000, kServer});
  dc::Payload p;
  const auto len = dc::encode(dc::RestartNode::Request{}, p);
  dc::TxFrames tx;
  ASSERT_EQ(dc::encode_transfer({dc::RestartNode::kDataTypeId, dc::RestartNode::kSignature, 12,
                                 dc::TransferKind::service_request, kClient, kServer, 17},
                                {p.data(), *len}, tx),
            dc::TxStatus::ok);
  const auto req = deliver(rx, tx, 0);
  ASSERT_TRUE(req);
  dc::TxFrames out;
  ASSERT_EQ(s.handle(*req, kServer, out), dc::ServeStatus::responded);
  ASSERT_EQ(out.count, 1u);
  const dc::CanId id = dc::parse_can_id(out.frames[0].id);
  EXPECT_EQ(id.kind, dc::TransferKind::service_response);
  EXPECT_EQ(id.data_type_id, dc::RestartNode::kDataTypeId);
  EXPECT_EQ(id.source_node, kServer);
  EXPECT_EQ(id.destination_node, kClient);
  EXPECT_EQ(id.priority, 12);
  EXPECT_EQ(tid_of(out), 17);
  EXPECT_EQ(out.frames[0].data[0], 0x80);  // ok = true
  EXPECT_EQ(node.restarts, 1);
}

TEST(ServiceServer, UnknownServicesBadRequestsDeclinesAndOtherNodesRequestsAreSortedOut) {
  ParamNode node;
  dc::ServiceServer s;
  s.add<dc::RestartNode>(&ParamNode::restart, &node);
  s.add<dc::ExecuteOpcode>(&ParamNode::never, &node);
  dc::RxTransfer t;
  t.kind = dc::TransferKind::service_request;
  t.source_node = kClient;
  t.destination_node = kServer;
  dc::TxFrames out;
  t.data_type_id = dc::GetSet::kDataTypeId;
  EXPECT_EQ(s.handle(t, kServer, out), dc::ServeStatus::unknown_service);
  t.data_type_id = dc::RestartNode::kDataTypeId;  // empty payload: RestartNode needs 5 bytes
  EXPECT_EQ(s.handle(t, kServer, out), dc::ServeStatus::bad_request);
  const std::uint8_t save[7] = {};
  t.data_type_id = dc::ExecuteOpcode::kDataTypeId;
  t.payload = save;
  EXPECT_EQ(s.handle(t, kServer, out), dc::ServeStatus::declined);
  EXPECT_EQ(s.handle(t, 43, out), dc::ServeStatus::not_addressed);
  t.kind = dc::TransferKind::message;
  EXPECT_EQ(s.handle(t, kServer, out), dc::ServeStatus::not_a_request);
  EXPECT_EQ(out.count, 0u);
  EXPECT_EQ(s.counters().requests, 3u);
  EXPECT_EQ(s.counters().unknown_service, 1u);
  EXPECT_EQ(s.counters().bad_request, 1u);
  EXPECT_EQ(s.counters().declined, 1u);
  EXPECT_EQ(s.counters().responded, 0u);
}

TEST(ServiceEndToEnd, AMultiFrameGetSetWriteAndItsResponseThroughFramesWithALostFirstAttempt) {
  ParamNode node;
  dc::ServiceServer server;
  server.add<dc::GetSet>(&ParamNode::get_set, &node);
  dc::Reassembler server_rx(dc::ReassemblerConfig{dc::accept_node_types, 2'000'000, kServer});
  dc::Reassembler client_rx(dc::ReassemblerConfig{dc::accept_node_types, 2'000'000, kClient});
  auto client = make_client(100 * kMs, 3);

  dc::GetSet::Request req;
  req.value = dc::param::Value::integer(3);
  req.name.assign("ESC_INDEX");
  dc::TxFrames tx;
  const int h = client.request<dc::GetSet>(0, req, kServer, tx);
  ASSERT_GE(h, 0);
  EXPECT_EQ(tx.count, 3u);  // 19 bytes + CRC
  // The first attempt is lost; the retry goes through.
  ASSERT_TRUE(client.poll(100 * kMs, tx));
  const auto got = deliver(server_rx, tx, 100 * kMs);
  ASSERT_TRUE(got);
  dc::TxFrames resp;
  ASSERT_EQ(server.handle(*got, kServer, resp), dc::ServeStatus::responded);
  const auto back = deliver(client_rx, resp, 101 * kMs);
  ASSERT_TRUE(back);
  const auto ev = client.on_transfer(*back);
  ASSERT_TRUE(ev);
  EXPECT_EQ(ev->handle, h);
  EXPECT_EQ(ev->attempts, 2);
  dc::GetSet::Response r;
  ASSERT_EQ(dc::decode(ev->payload, r), dc::DecodeStatus::ok);
  EXPECT_EQ(r.value.integer_value, 3);
  EXPECT_EQ(r.name.str(), "ESC_INDEX");
  EXPECT_EQ(node.esc_index.integer_value, 3);
}

TEST(ServiceEndToEnd, ClientAndServerAllocateNothing) {
  ADRC_SKIP_WITHOUT_ALLOC_COUNTING();
  ParamNode node;
  dc::ServiceServer server;
  server.add<dc::GetSet>(&ParamNode::get_set, &node);
  dc::Reassembler server_rx(dc::ReassemblerConfig{dc::accept_node_types, 2'000'000, kServer});
  dc::Reassembler client_rx(dc::ReassemblerConfig{dc::accept_node_types, 2'000'000, kClient});
  auto client = make_client();
  dc::GetSet::Request req;
  req.name.assign("ESC_INDEX");
  dc::TxFrames tx, resp;
  int completed = 0;
  adrc::test::AllocationCounter counter;
  for (int i = 0; i < 200; ++i) {
    const std::uint64_t t = static_cast<std::uint64_t>(i) * kMs;
    (void)client.request<dc::GetSet>(t, req, kServer, tx);
    if (const auto got = deliver(server_rx, tx, t)) {
      (void)server.handle(*got, kServer, resp);
      if (const auto back = deliver(client_rx, resp, t)) completed += client.on_transfer(*back).has_value();
    }
    (void)client.poll(t, tx);
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(completed, 200);
}
