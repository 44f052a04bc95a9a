// SocketCAN adapter logic that needs no CAN bus: the frame and filter codec, option checks,
// error classification and messages, interface-info formatting. Runs on any host.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/netlink.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <set>
#include <string>

#include "can/interface.hpp"
#include "can/socketcan.hpp"
#include "can/socketcan_codec.hpp"
#include "vcan_env.hpp"

namespace adrc::can {
namespace {

using adrc::test::frame_grid;
using adrc::test::same_frame;

TEST(SocketCanCodec, EveryValidFrameSurvivesEncodeDecode) {
  // Given every frame of the grid (classic, remote, FD, both id widths)
  for (const Frame& f : frame_grid(true, 1)) {
    ASSERT_TRUE(frame_is_valid(f)) << adrc::test::describe(f);
    // When it is encoded for the kernel and decoded again
    canfd_frame raw;
    const std::size_t bytes = kernel::encode(f, raw);
    Frame back;
    back.data.fill(0xEE);
    // Then the size is the kernel's MTU for its kind, the flags are the kernel's, and it is equal
    EXPECT_EQ(bytes, f.fd ? CANFD_MTU : CAN_MTU);
    EXPECT_EQ((raw.can_id & CAN_EFF_FLAG) != 0, f.extended);
    EXPECT_EQ((raw.can_id & CAN_RTR_FLAG) != 0, f.rtr);
    EXPECT_EQ((raw.can_id & CAN_ERR_FLAG), 0u);
    EXPECT_EQ(raw.len, f.len);
    if (f.fd) {
      EXPECT_EQ(raw.flags, f.brs ? (CANFD_FDF | CANFD_BRS) : CANFD_FDF);
    }
    ASSERT_EQ(kernel::decode(raw, bytes, back), kernel::Decoded::data);
    EXPECT_TRUE(same_frame(f, back));
    for (std::size_t i = back.len; i < kFdMaxLen; ++i) ASSERT_EQ(back.data[i], 0) << i;
  }
}

TEST(SocketCanCodec, ClassicEncodingLeavesNoStrayBytes) {
  Frame f;
  f.id = 0x7FF;
  f.len = 3;
  f.data = {1, 2, 3, 4, 5, 6, 7, 8};  // bytes past len must not reach the wire
  canfd_frame raw;
  ASSERT_EQ(kernel::encode(f, raw), CAN_MTU);
  EXPECT_EQ(raw.data[2], 3);
  for (int i = 3; i < CANFD_MAX_DLEN; ++i) EXPECT_EQ(raw.data[i], 0) << i;
  EXPECT_EQ(raw.flags, 0);
  EXPECT_EQ(raw.__res0, 0);
  EXPECT_EQ(raw.__res1, 0);
}

TEST(SocketCanCodec, OnlyTheKernelsTwoSizesDecode) {
  canfd_frame raw{};
  raw.can_id = 0x123;
  raw.len = 2;
  Frame out;
  for (std::size_t n = 0; n <= sizeof(canfd_frame) + 8; ++n) {
    const auto expected =
        (n == CAN_MTU || n == CANFD_MTU) ? kernel::Decoded::data : kernel::Decoded::bad_size;
    EXPECT_EQ(kernel::decode(raw, n, out), expected) << n;
  }
}

TEST(SocketCanCodec, ErrorFramesDecodeToTheirClass) {
  for (std::uint32_t cls = 1; cls <= CAN_ERR_CNT; cls <<= 1) {
    canfd_frame raw{};
    raw.can_id = CAN_ERR_FLAG | cls;
    raw.len = CAN_ERR_DLC;
    raw.data[1] = CAN_ERR_CRTL_RX_WARNING;
    raw.data[6] = 97;
    Frame out;
    ASSERT_EQ(kernel::decode(raw, CAN_MTU, out), kernel::Decoded::error);
    EXPECT_EQ(out.id, cls);
    EXPECT_EQ(out.len, CAN_ERR_DLC);
    EXPECT_EQ(out.data[1], CAN_ERR_CRTL_RX_WARNING);
    EXPECT_EQ(out.data[6], 97);
  }
}

TEST(SocketCanCodec, FiltersCarryFormatAndInversionAsKernelFlags) {
  struct Case {
    Filter f;
    canid_t id, mask;
  };
  const Case cases[] = {
      {{0x123, 0x7FF, Filter::Format::any, false}, 0x123, 0x7FF},
      {{0x123, 0x7FF, Filter::Format::standard, false}, 0x123, 0x7FF | CAN_EFF_FLAG},
      {{0x123, 0x7FF, Filter::Format::extended, false}, 0x123 | CAN_EFF_FLAG, 0x7FF | CAN_EFF_FLAG},
      {{0x100, 0x700, Filter::Format::any, true}, 0x100 | CAN_INV_FILTER, 0x700},
      {Filter::exact(0x1FFFFFFF, true), 0x1FFFFFFF | CAN_EFF_FLAG, CAN_EFF_MASK | CAN_EFF_FLAG},
      {Filter::exact(0x7FF, false), 0x7FF, CAN_SFF_MASK | CAN_EFF_FLAG},
  };
  for (const Case& c : cases) {
    const can_filter k = kernel::encode(c.f);
    EXPECT_EQ(k.can_id, c.id) << std::hex << c.f.id;
    EXPECT_EQ(k.can_mask, c.mask) << std::hex << c.f.id;
  }
}

// Each bad option is refused before any system call, with the value and the allowed range.
TEST(SocketOptions, BadOptionsThrowNamingValueAndRange) {
  struct Case {
    std::string iface;
    Options options;
    std::string expected_text;
  };
  std::vector<Case> cases;
  cases.push_back({"", {}, "allowed: 1 to 15"});
  cases.push_back({"a_very_long_name0", {}, "(17 characters)"});
  Options many;
  many.filters.resize(kMaxFilters + 1);
  cases.push_back({"vcan0", many, "filters (count) = 513 is out of range; allowed: [0, 512]"});
  Options std_too_wide;
  std_too_wide.filters = {{0x800, 0x7FF, Filter::Format::standard, false}};
  cases.push_back({"vcan0", std_too_wide, "id 2048"});
  Options mask_too_wide;
  mask_too_wide.filters = {Filter::exact(1, true), {0, 0x3FFFFFFF, Filter::Format::any, false}};
  cases.push_back({"vcan0", mask_too_wide, "filter 1 = id 0 / mask 1073741823"});
  Options err_mask;
  err_mask.error_mask = CAN_ERR_FLAG;
  cases.push_back({"vcan0", err_mask, "error mask = 536870912"});
  Options rcvbuf;
  rcvbuf.rcvbuf_bytes = -1;
  cases.push_back({"vcan0", rcvbuf, "-1"});
  for (const Case& c : cases) {
    try {
      (void)Socket::open(c.iface, c.options);
      ADD_FAILURE() << "no exception for '" << c.expected_text << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.expected_text), std::string::npos) << e.what();
    }
  }
}

TEST(SocketErrors, ErrnoClassification) {
  EXPECT_EQ(classify_setup_errno(EAFNOSUPPORT, true), SocketErrorKind::no_socketcan_in_kernel);
  EXPECT_EQ(classify_setup_errno(EPROTONOSUPPORT, true), SocketErrorKind::no_socketcan_in_kernel);
  EXPECT_EQ(classify_setup_errno(EAFNOSUPPORT, false), SocketErrorKind::other);
  EXPECT_EQ(classify_setup_errno(ENODEV, false), SocketErrorKind::no_such_interface);
  EXPECT_EQ(classify_setup_errno(ENXIO, false), SocketErrorKind::no_such_interface);
  EXPECT_EQ(classify_setup_errno(ENETDOWN, false), SocketErrorKind::interface_down);
  for (bool creating : {false, true}) {
    EXPECT_EQ(classify_setup_errno(EPERM, creating), SocketErrorKind::permission);
    EXPECT_EQ(classify_setup_errno(EACCES, creating), SocketErrorKind::permission);
    EXPECT_EQ(classify_setup_errno(EINVAL, creating), SocketErrorKind::other);
    EXPECT_EQ(classify_setup_errno(ENOMEM, creating), SocketErrorKind::other);
  }
}

TEST(SocketErrors, MessagesSayWhatToDo) {
  struct Case {
    SocketErrorKind kind;
    int err;
    std::vector<std::string> texts;
  };
  const Case cases[] = {
      {SocketErrorKind::no_socketcan_in_kernel,
       EAFNOSUPPORT,
       {"no SocketCAN", "scripts/vcan-sandbox", "Address family not supported"}},
      {SocketErrorKind::no_such_interface,
       ENODEV,
       {"sudo ip link add dev can7 type vcan", "scripts/vcan-sandbox --iface can7"}},
      {SocketErrorKind::interface_down, 0, {"is down", "sudo ip link set dev can7 up", "bitrate"}},
      {SocketErrorKind::not_a_can_interface, 0, {"'can7' is not a CAN interface"}},
      {SocketErrorKind::fd_not_supported, 0, {"mtu 72"}},
      {SocketErrorKind::permission, EPERM, {"Not permitted", "Operation not permitted"}},
      {SocketErrorKind::virtual_interface, 0, {"virtual", "no controller"}},
      {SocketErrorKind::other, EIO, {"bind failed: Input/output error"}},
  };
  std::set<std::string> names;
  for (const Case& c : cases) {
    const std::string m = describe_setup_error(c.kind, "can7", "bind", c.err);
    EXPECT_NE(m.find("'can7'"), std::string::npos) << m;
    for (const auto& t : c.texts) EXPECT_NE(m.find(t), std::string::npos) << t << " in: " << m;
    names.insert(to_string(c.kind));
  }
  EXPECT_EQ(names.size(), std::size(cases));  // every kind has its own name
}

TEST(SocketErrors, OpeningOnThisHostFailsClearlyOrFindsNoInterface) {
  // Given this host's kernel, with or without SocketCAN
  const int probe = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  const int probe_errno = errno;
  if (probe >= 0) ::close(probe);
  // When a socket is opened on an interface that cannot exist
  try {
    (void)Socket::open("adrc-none0");
    FAIL() << "open succeeded";
  } catch (const SocketError& e) {
    // Then the error says what is missing: SocketCAN itself, or the interface
    if (probe < 0 && (probe_errno == EAFNOSUPPORT || probe_errno == EPROTONOSUPPORT)) {
      EXPECT_EQ(e.kind(), SocketErrorKind::no_socketcan_in_kernel) << e.what();
      EXPECT_NE(std::string(e.what()).find("scripts/vcan-sandbox"), std::string::npos);
    } else {
      EXPECT_EQ(e.kind(), SocketErrorKind::no_such_interface) << e.what();
    }
  }
}

TEST(SocketStatus, NamesAreDistinct) {
  std::set<std::string> recv{to_string(RecvStatus::frame), to_string(RecvStatus::error_frame),
                             to_string(RecvStatus::timeout), to_string(RecvStatus::error)};
  std::set<std::string> send{to_string(SendStatus::ok), to_string(SendStatus::dropped_enobufs),
                             to_string(SendStatus::dropped_would_block),
                             to_string(SendStatus::invalid_frame), to_string(SendStatus::error)};
  EXPECT_EQ(recv.size(), 4u);
  EXPECT_EQ(send.size(), 5u);
}

TEST(InterfaceFormat, Bitrates) {
  const std::pair<std::uint32_t, const char*> cases[] = {{0, "not set"},
                                                         {1'000'000, "1 Mbit/s"},
                                                         {8'000'000, "8 Mbit/s"},
                                                         {500'000, "500 kbit/s"},
                                                         {125'000, "125 kbit/s"},
                                                         {83'333, "83.333 kbit/s"},
                                                         {33'300, "33.300 kbit/s"},
                                                         {1'000, "1 kbit/s"},
                                                         {999, "999 bit/s"},
                                                         {1'000'001, "1000.001 kbit/s"}};
  for (const auto& [bps, text] : cases) EXPECT_EQ(format_bitrate(bps), text) << bps;
}

TEST(InterfaceFormat, KernelBusStatesMapOneToOne) {
  const BusState expected[] = {BusState::error_active,  BusState::error_warning,
                               BusState::error_passive, BusState::bus_off,
                               BusState::stopped,       BusState::sleeping};
  std::set<std::string> names;
  for (int s = CAN_STATE_ERROR_ACTIVE; s < CAN_STATE_MAX; ++s) {
    EXPECT_EQ(bus_state_from_kernel(s), expected[s]) << s;
    names.insert(to_string(bus_state_from_kernel(s)));
  }
  EXPECT_EQ(names.size(), std::size(expected));
  for (int s : {-1, static_cast<int>(CAN_STATE_MAX), 100})
    EXPECT_EQ(bus_state_from_kernel(s), BusState::unknown);
  EXPECT_STREQ(to_string(BusState::bus_off), "bus-off");
  EXPECT_STREQ(to_string(BusState::error_passive), "error-passive");
}

TEST(InterfaceFormat, LinkKinds) {
  EXPECT_EQ(link_kind_from("can", true), LinkKind::can);
  EXPECT_EQ(link_kind_from("vcan", true), LinkKind::vcan);
  EXPECT_EQ(link_kind_from("vxcan", true), LinkKind::vxcan);
  EXPECT_EQ(link_kind_from("", true), LinkKind::other_can);
  EXPECT_EQ(link_kind_from("slcan", true), LinkKind::other_can);
  for (const char* k : {"", "can", "vcan", "veth"})
    EXPECT_EQ(link_kind_from(k, false), LinkKind::not_can);
}

InterfaceInfo link(const char* name, LinkKind kind, const char* kind_name, std::uint32_t mtu) {
  InterfaceInfo info;
  info.name = name;
  info.kind = kind;
  info.kind_name = kind_name;
  info.up = true;
  info.mtu = mtu;
  return info;
}

InterfaceInfo controller(BusState state) {
  InterfaceInfo info = link("can0", LinkKind::can, "can", 16);
  info.state = state;
  info.bit_timing = BitTiming{500'000, 875, 125};
  info.error_counters = ErrorCounters{128, 5};
  info.restart_ms = 100;
  return info;
}

TEST(InterfaceFormat, ControllerLineHasEveryFact) {
  for (BusState s : {BusState::error_active, BusState::error_warning, BusState::error_passive,
                     BusState::bus_off, BusState::stopped, BusState::sleeping, BusState::unknown}) {
    const std::string line = format_interface_info(controller(s));
    EXPECT_EQ(line,
              "can0: CAN controller (can), up, mtu 16 (classic CAN); bitrate 500 kbit/s, sample "
              "point 87.5%; state " +
                  std::string(to_string(s)) + "; error counters tx 128 rx 5; restart-ms 100");
  }
  InterfaceInfo bare = controller(BusState::bus_off);
  bare.up = false;
  bare.mtu = 72;
  bare.restart_ms = 0;
  bare.error_counters.reset();
  EXPECT_EQ(format_interface_info(bare),
            "can0: CAN controller (can), down, mtu 72 (CAN FD capable); bitrate 500 kbit/s, sample "
            "point 87.5%; state bus-off; restart-ms 0 (no automatic restart after bus-off)");
  bare.bit_timing.reset();
  bare.state.reset();
  bare.restart_ms.reset();
  EXPECT_EQ(format_interface_info(bare),
            "can0: CAN controller (can), down, mtu 72 (CAN FD capable); the driver reports no "
            "controller data");
}

TEST(InterfaceFormat, VirtualAndNonCanInterfacesSaySo) {
  InterfaceInfo v = link("vcan0", LinkKind::vcan, "vcan", 72);
  EXPECT_TRUE(v.is_virtual());
  EXPECT_EQ(format_interface_info(v),
            "vcan0: virtual CAN bus (vcan), up, mtu 72 (CAN FD capable); virtual: no controller, "
            "so bit rate, bus state and error counters do not apply");
  v.kind = LinkKind::vxcan;
  v.kind_name = "vxcan";
  EXPECT_NE(format_interface_info(v).find("virtual CAN tunnel (vxcan)"), std::string::npos);
  InterfaceInfo lo;
  lo.name = "lo";
  EXPECT_FALSE(lo.is_can());
  EXPECT_EQ(format_interface_info(lo), "lo: not a CAN interface");
}

TEST(InterfaceQuery, WorksWithoutSocketCan) {
  // Netlink answers for any interface, CAN or not, on every kernel.
  const InterfaceInfo lo = query_interface("lo");
  EXPECT_EQ(lo.kind, LinkKind::not_can);
  EXPECT_TRUE(lo.up);
  EXPECT_GT(lo.mtu, 0u);
  for (const char* bad : {"adrc-none0", "", "name_that_is_too_long"}) {
    try {
      (void)query_interface(bad);
      ADD_FAILURE() << bad;
    } catch (const SocketError& e) {
      EXPECT_EQ(e.kind(), SocketErrorKind::no_such_interface) << e.what();
    }
  }
  // Controller calls refuse an interface that is not CAN, before asking libsocketcan
  try {
    restart_controller("lo");
    ADD_FAILURE() << "restart on lo";
  } catch (const SocketError& e) {
    EXPECT_EQ(e.kind(), SocketErrorKind::not_a_can_interface) << e.what();
  }
  EXPECT_THROW(set_bitrate("lo", 0), std::invalid_argument);
  EXPECT_THROW(set_bitrate("lo", 1'000'001), std::invalid_argument);
}

}  // namespace
}  // namespace adrc::can
