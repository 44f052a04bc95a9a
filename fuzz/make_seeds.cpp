// Writes the seed corpora of the fuzz targets, from the reference frames of
// /work/shared/reference/dronecan.md (tests/can/golden_frames.hpp) and frames of every bench
// type. Usage: fuzz_make_seeds DIR  (creates DIR/<target>/seed_<n>)
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "can/bench_frames.hpp"
#include "can/candump_parse.hpp"
#include "can/dronecan/messages.hpp"
#include "can/dronecan/param.hpp"
#include "can/dronecan/protocol_types.hpp"
#include "fuzz_input.hpp"
#include "golden_frames.hpp"

namespace fs = std::filesystem;
namespace dc = adrc::can::dronecan;
namespace bench = adrc::can::bench;
using Bytes = std::vector<std::uint8_t>;

namespace {

void write(const fs::path& dir, const std::vector<Bytes>& seeds) {
  fs::create_directories(dir);
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    std::ofstream f(dir / ("seed_" + std::to_string(i)), std::ios::binary);
    f.write(reinterpret_cast<const char*>(seeds[i].data()),
            static_cast<std::streamsize>(seeds[i].size()));
  }
}

adrc::can::Frame golden(const adrc::test::GoldenFrame& g) {
  adrc::can::Frame f;
  f.id = g.id;
  f.extended = true;
  f.len = static_cast<std::uint8_t>(g.data.size());
  std::copy(g.data.begin(), g.data.end(), f.data.begin());
  return f;
}

Bytes records(const std::vector<adrc::can::Frame>& frames) {
  Bytes b;
  for (const auto& f : frames) adrc::fuzz::append_record(b, f);
  return b;
}

std::vector<adrc::can::Frame> transfer(const dc::TxFrames& tx) {
  return {tx.view().begin(), tx.view().end()};
}

Bytes text(const std::string& s) {
  return {s.begin(), s.end()};
}

adrc::can::Frame ext(std::uint32_t id, const Bytes& data) {
  adrc::can::Frame f;
  f.id = id;
  f.extended = true;
  f.len = static_cast<std::uint8_t>(data.size());
  std::copy(data.begin(), data.end(), f.data.begin());
  return f;
}

template <class T>
Bytes payload_of(const T& msg) {
  dc::Payload p;
  const std::size_t n = *dc::encode(msg, p);
  return {p.begin(), p.begin() + static_cast<std::ptrdiff_t>(n)};
}

// Frames of a service transfer from `from` to `to`.
template <class T>
std::vector<adrc::can::Frame> service_frames(const T& msg, std::uint16_t type, std::uint64_t sig,
                                             dc::TransferKind kind, std::uint8_t from,
                                             std::uint8_t to) {
  const Bytes p = payload_of(msg);
  dc::TxFrames tx;
  dc::encode_transfer({type, sig, 24, kind, from, to, 3}, p, tx);
  return {tx.view().begin(), tx.view().end()};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const fs::path root = argv[1];
  const auto& goldens = adrc::test::golden_frames();

  // DroneCAN frames: the reference frames, ESC Status transfers, a long RawCommand.
  dc::TransferIdTable tids;
  dc::TxFrames tx;
  const dc::EscStatus status = adrc::test::sample_esc_status(0);
  dc::encode_message(status, 16, 20, tids, tx);
  const auto status20 = transfer(tx);
  dc::encode_message(status, 16, 21, tids, tx);
  const auto status21 = transfer(tx);
  dc::RawCommand raw;
  raw.count = 8;
  for (int i = 0; i < 8; ++i) raw.cmd[static_cast<std::size_t>(i)] = 1000 * i - 4000;
  dc::encode_message(raw, 8, 10, tids, tx);
  const auto raw8 = transfer(tx);

  std::vector<Bytes> rx_seeds;
  std::vector<adrc::can::Frame> all;
  for (const auto& g : goldens) {
    rx_seeds.push_back(records({golden(g)}));
    all.push_back(golden(g));
  }
  rx_seeds.push_back(records(all));
  rx_seeds.push_back(records(status20));
  rx_seeds.push_back(
      records({status20[0], status21[0], status20[1], status21[1], status21[2], status20[2]}));
  rx_seeds.push_back(records(raw8));
  // The allocation exchange of the DroneCAN specification (anonymous requests, multi-frame
  // answers), and service transfers to and from node 42.
  rx_seeds.push_back(records({
      ext(0x1EEE8100, {0x01, 0x44, 0xC0, 0x8B, 0x63, 0x5E, 0x05, 0xC0}),
      ext(0x1E000101, {0x00, 0x44, 0xC0, 0x8B, 0x63, 0x5E, 0x05, 0xC0}),
      ext(0x1EEBE500, {0x00, 0xF4, 0xBC, 0x10, 0x96, 0xDF, 0x11, 0xC1}),
      ext(0x1E000101, {0x05, 0xB0, 0x00, 0x44, 0xC0, 0x8B, 0x63, 0x81}),
      ext(0x1E000101, {0x5E, 0x05, 0xF4, 0xBC, 0x10, 0x96, 0xDF, 0x21}),
      ext(0x1E000101, {0x11, 0x41}),
      ext(0x1E41E100, {0x00, 0xA8, 0xBA, 0x54, 0x47, 0xC2}),
      ext(0x1E000101, {0x29, 0xBA, 0xFA, 0x44, 0xC0, 0x8B, 0x63, 0x82}),
      ext(0x1E000101, {0x5E, 0x05, 0xF4, 0xBC, 0x10, 0x96, 0xDF, 0x22}),
      ext(0x1E000101, {0x11, 0xA8, 0xBA, 0x54, 0x47, 0x42}),
  }));
  dc::GetSet::Request set;
  set.value = dc::param::Value::integer(2);
  set.name.assign("ESC_INDEX");
  dc::GetSet::Response set_resp;
  set_resp.value = set.value;
  set_resp.name = set.name;
  dc::GetNodeInfo::Response info;
  info.name.assign("org.adrc-hil.test-esc");
  rx_seeds.push_back(records(service_frames(set, dc::GetSet::kDataTypeId, dc::GetSet::kSignature,
                                            dc::TransferKind::service_request, 127, 42)));
  rx_seeds.push_back(records(service_frames(set_resp, dc::GetSet::kDataTypeId,
                                            dc::GetSet::kSignature,
                                            dc::TransferKind::service_response, 43, 42)));
  rx_seeds.push_back(records(service_frames(info, dc::GetNodeInfo::kDataTypeId,
                                            dc::GetNodeInfo::kSignature,
                                            dc::TransferKind::service_response, 43, 42)));
  write(root / "reassembler", rx_seeds);

  // Payloads: selector (type), priority, node, transfer ID, payload.
  std::vector<Bytes> codec_seeds;
  const std::uint8_t selectors[] = {2, 0, 0, 0, 3};  // NodeStatus, 3 x RawCommand, ArmingStatus
  for (std::size_t i = 0; i < goldens.size(); ++i) {
    Bytes b = {selectors[i], 8, 10, 3};
    b.insert(b.end(), goldens[i].data.begin(), goldens[i].data.end() - 1);
    codec_seeds.push_back(b);
  }
  dc::Payload p;
  const std::size_t status_len = *dc::encode(status, p);
  Bytes b = {1, 16, 20, 0};
  b.insert(b.end(), p.begin(), p.begin() + static_cast<std::ptrdiff_t>(status_len));
  codec_seeds.push_back(b);
  const auto add = [&](std::uint8_t selector, const Bytes& p) {
    Bytes c = {selector, 24, 42, 1};
    c.insert(c.end(), p.begin(), p.end());
    codec_seeds.push_back(c);
  };
  dc::Allocation alloc;
  alloc.node_id = 125;
  alloc.unique_id.assign(Bytes{0x44, 0xC0, 0x8B, 0x63, 0x5E, 0x05, 0xF4, 0xBC, 0x10, 0x96, 0xDF,
                               0x11, 0xA8, 0xBA, 0x54, 0x47});
  add(4, payload_of(alloc));
  dc::LogMessage log_msg;
  log_msg.level = dc::LogMessage::kWarning;
  log_msg.source.assign("esc");
  log_msg.text.assign("overtemperature");
  add(5, payload_of(log_msg));
  add(6, {});
  add(7, payload_of(info));
  add(8, payload_of(dc::RestartNode::Request{}));
  add(9, payload_of(dc::RestartNode::Response{true}));
  add(10, payload_of(set));
  dc::GetSet::Request set_str;
  set_str.value = *dc::param::Value::string("front-left");
  set_str.name.assign("LABEL");
  add(10, payload_of(set_str));
  add(11, payload_of(set_resp));
  add(12, payload_of(dc::ExecuteOpcode::Request{}));
  add(13, payload_of(dc::ExecuteOpcode::Response{0, true}));
  write(root / "dronecan_codec", codec_seeds);

  // Node events (fuzz_dronecan_nodes): op, time step, arguments.
  std::vector<Bytes> node_seeds;
  const Bytes uid = {0x44, 0xC0, 0x8B, 0x63, 0x5E, 0x05, 0xF4, 0xBC,
                     0x10, 0x96, 0xDF, 0x11, 0xA8, 0xBA, 0x54, 0x47};
  Bytes exchange;
  const auto stage = [&](std::uint8_t flags, std::size_t offset, std::size_t n) {
    exchange.insert(exchange.end(), {0, 10, flags, 0, static_cast<std::uint8_t>(n)});
    exchange.insert(exchange.end(), uid.begin() + static_cast<std::ptrdiff_t>(offset),
                    uid.begin() + static_cast<std::ptrdiff_t>(offset + n));
  };
  stage(3, 0, 6);
  stage(1, 6, 6);
  stage(1, 12, 4);
  node_seeds.push_back(exchange);
  // NodeStatus from 42, identification, then the allocatee hearing its own prefix and polling.
  node_seeds.push_back({1, 1, 42, 2, 1, 1, 0xAA, 0xBB, 4, 250, 4, 250, 3, 1, 0, 6, 1, 4, 100});
  // Client calls, answers and timeouts.
  node_seeds.push_back({5, 0, 1, 42, 0, 6, 1, 2, 1, 42, 1, 0, 0, 7, 20, 7, 20, 7, 20});
  write(root / "dronecan_nodes", node_seeds);

  // Bench frames.
  std::vector<adrc::can::Frame> bench_frames(5);
  bench::encode(bench::ImuRate{{0.1, -2.0, 20.0}, 7, true, false}, bench_frames[0]);
  bench::encode(bench::ImuAttitude{{0.5, 0.5, -0.5, 0.5}, 7, true}, bench_frames[1]);
  bench::encode(bench::ImuFd{7, 1000, {0.1, -2.0, 20.0}, {0.5, 0.5, -0.5, 0.5}, true, false},
                bench_frames[2]);
  bench::encode(bench::TorqueCommand{{1e-3, -2e-3, 9.6e-3}, 7, true, false}, bench_frames[3]);
  bench::encode(bench::TorqueCommandFd{7, 1001, {1e-3, -2e-3, 9.6e-3}, true, false},
                bench_frames[4]);
  std::vector<Bytes> bench_seeds;
  for (const auto& f : bench_frames) bench_seeds.push_back(records({f}));
  bench_seeds.push_back(records(bench_frames));
  write(root / "bench_frames", bench_seeds);

  // candump text in both formats.
  std::vector<Bytes> text_seeds;
  std::string log;
  for (const auto& g : goldens) log += "(1700000000.000100) vcan0 " + std::string(g.candump) + "\n";
  text_seeds.push_back(text(log));
  adrc::can::LoggedFrame lf;
  lf.has_timestamp = true;
  lf.iface = {'c', 'a', 'n', '0'};
  std::string bench_log;
  for (const auto& f : bench_frames) {
    lf.frame = f;
    char buf[192];
    bench_log.append(buf, adrc::can::format_candump_log(lf, buf, sizeof buf));
    bench_log += "\n";
  }
  text_seeds.push_back(text(bench_log));
  text_seeds.push_back(
      text("  vcan0  0804060A   [5]  00 03 34 40 C0\n"
           "(1700000000.000100)  vcan0  1801550A   [8]  01 00 00 00 00 00 00 C0   '........'\n"
           "(2023-11-14 22:13:20.000100)  vcan0  080   [2]  01 02\n"
           "  vcan0  RX B E  088  [12]  00 01 02 03 04 05 06 07 08 09 0A 0B\n"
           "  vcan0       123   [3]  remote request\n"
           "  vcan0  20000004   [8]  00 04 00 00 00 00 00 00   ERRORFRAME\n"));
  text_seeds.push_back(
      text("(1.0) vcan0 123#R3\n(1.0) vcan0 123#1122334455667788_C\n"
           "(1.0) vcan0 088##3\n(0.5) can1 7FF#11.22 T\n"));
  write(root / "candump_parse", text_seeds);
  return 0;
}
