#include "can/interface.hpp"

#include <libsocketcan.h>
#include <linux/if_link.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>
#include <net/if.h>
#include <net/if_arp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include "common/config_error.hpp"

namespace adrc::can {

const char* to_string(BusState state) noexcept {
  switch (state) {
    case BusState::error_active:
      return "error-active";
    case BusState::error_warning:
      return "error-warning";
    case BusState::error_passive:
      return "error-passive";
    case BusState::bus_off:
      return "bus-off";
    case BusState::stopped:
      return "stopped";
    case BusState::sleeping:
      return "sleeping";
    case BusState::unknown:
      return "unknown";
  }
  return "unknown";
}

const char* to_string(LinkKind kind) noexcept {
  switch (kind) {
    case LinkKind::can:
      return "CAN controller";
    case LinkKind::vcan:
      return "virtual CAN bus";
    case LinkKind::vxcan:
      return "virtual CAN tunnel";
    case LinkKind::other_can:
      return "CAN interface";
    case LinkKind::not_can:
      return "not a CAN interface";
  }
  return "?";
}

BusState bus_state_from_kernel(int can_state) noexcept {
  switch (can_state) {
    case CAN_STATE_ERROR_ACTIVE:
      return BusState::error_active;
    case CAN_STATE_ERROR_WARNING:
      return BusState::error_warning;
    case CAN_STATE_ERROR_PASSIVE:
      return BusState::error_passive;
    case CAN_STATE_BUS_OFF:
      return BusState::bus_off;
    case CAN_STATE_STOPPED:
      return BusState::stopped;
    case CAN_STATE_SLEEPING:
      return BusState::sleeping;
    default:
      return BusState::unknown;
  }
}

LinkKind link_kind_from(std::string_view kind_name, bool is_can_link) noexcept {
  if (!is_can_link) return LinkKind::not_can;
  if (kind_name == "can") return LinkKind::can;
  if (kind_name == "vcan") return LinkKind::vcan;
  if (kind_name == "vxcan") return LinkKind::vxcan;
  return LinkKind::other_can;
}

std::string format_bitrate(std::uint32_t bitrate_bps) {
  if (bitrate_bps == 0) return "not set";
  char buf[32];
  if (bitrate_bps % 1'000'000 == 0) {
    std::snprintf(buf, sizeof(buf), "%u Mbit/s", bitrate_bps / 1'000'000);
  } else if (bitrate_bps % 1000 == 0) {
    std::snprintf(buf, sizeof(buf), "%u kbit/s", bitrate_bps / 1000);
  } else if (bitrate_bps >= 1000) {
    std::snprintf(buf, sizeof(buf), "%u.%03u kbit/s", bitrate_bps / 1000, bitrate_bps % 1000);
  } else {
    std::snprintf(buf, sizeof(buf), "%u bit/s", bitrate_bps);
  }
  return buf;
}

std::string format_interface_info(const InterfaceInfo& info) {
  std::string s = info.name + ": " + to_string(info.kind);
  if (!info.is_can()) return s;
  if (!info.kind_name.empty()) s += " (" + info.kind_name + ")";
  s += info.up ? ", up" : ", down";
  s += ", mtu " + std::to_string(info.mtu) +
       (info.fd_capable() ? " (CAN FD capable)" : " (classic CAN)");
  if (info.is_virtual()) {
    return s + "; virtual: no controller, so bit rate, bus state and error counters do not apply";
  }
  if (info.bit_timing) {
    const BitTiming& bt = *info.bit_timing;
    s += "; bitrate " + format_bitrate(bt.bitrate_bps);
    if (bt.sample_point_permille != 0) {
      s += ", sample point " + std::to_string(bt.sample_point_permille / 10) + "." +
           std::to_string(bt.sample_point_permille % 10) + "%";
    }
  }
  if (info.state) s += std::string("; state ") + to_string(*info.state);
  if (info.error_counters) {
    s += "; error counters tx " + std::to_string(info.error_counters->tx) + " rx " +
         std::to_string(info.error_counters->rx);
  }
  if (info.restart_ms) {
    s += "; restart-ms " + std::to_string(*info.restart_ms);
    if (*info.restart_ms == 0) s += " (no automatic restart after bus-off)";
  }
  if (info.kind == LinkKind::can && !info.bit_timing && !info.state) {
    s += "; the driver reports no controller data";
  }
  return s;
}

namespace {

struct LinkAttributes {
  unsigned short type = 0;
  unsigned flags = 0;
  std::uint32_t mtu = 0;
  std::string kind;
};

// Reads the attribute list of an RTM_NEWLINK message.
void parse_link_attributes(const ifinfomsg* ifi, int len, LinkAttributes& out) {
  out.type = ifi->ifi_type;
  out.flags = ifi->ifi_flags;
  for (auto* a = reinterpret_cast<const rtattr*>(reinterpret_cast<const char*>(ifi) +
                                                 NLMSG_ALIGN(sizeof(ifinfomsg)));
       RTA_OK(a, len); a = RTA_NEXT(a, len)) {
    if (a->rta_type == IFLA_MTU && RTA_PAYLOAD(a) >= sizeof(std::uint32_t)) {
      std::memcpy(&out.mtu, RTA_DATA(a), sizeof(std::uint32_t));
    } else if (a->rta_type == IFLA_LINKINFO) {
      int inner_len = static_cast<int>(RTA_PAYLOAD(a));
      for (auto* b = static_cast<const rtattr*>(RTA_DATA(a)); RTA_OK(b, inner_len);
           b = RTA_NEXT(b, inner_len)) {
        if (b->rta_type == IFLA_INFO_KIND) {
          const char* kind = static_cast<const char*>(RTA_DATA(b));
          out.kind.assign(kind, strnlen(kind, RTA_PAYLOAD(b)));
        }
      }
    }
  }
}

// One RTM_GETLINK request over rtnetlink for interface index `index`.
LinkAttributes query_link(const std::string& name, unsigned index) {
  const int fd = ::socket(AF_NETLINK, SOCK_RAW | SOCK_CLOEXEC, NETLINK_ROUTE);
  if (fd < 0) {
    const int err = errno;
    const auto kind = classify_setup_errno(err, false);
    throw SocketError(kind, err, describe_setup_error(kind, name, "socket(AF_NETLINK)", err));
  }
  struct Request {
    nlmsghdr header;
    ifinfomsg info;
  } request{};
  request.header.nlmsg_len = sizeof(request);
  request.header.nlmsg_type = RTM_GETLINK;
  request.header.nlmsg_flags = NLM_F_REQUEST;
  request.header.nlmsg_seq = 1;
  request.info.ifi_family = AF_UNSPEC;
  request.info.ifi_index = static_cast<int>(index);

  std::vector<char> reply(16384);  // operator new's alignment suits nlmsghdr
  int err = 0;
  ssize_t n = -1;
  if (::send(fd, &request, sizeof(request), 0) < 0) {
    err = errno;
  } else {
    n = ::recv(fd, reply.data(), reply.size(), 0);
    if (n < 0) err = errno;
  }
  ::close(fd);

  LinkAttributes out;
  bool found = false;
  const std::size_t size = n > 0 ? static_cast<std::size_t>(n) : 0;
  for (std::size_t off = 0; err == 0 && off + sizeof(nlmsghdr) <= size;) {
    const auto* h = reinterpret_cast<const nlmsghdr*>(reply.data() + off);
    if (h->nlmsg_len < sizeof(nlmsghdr) || off + h->nlmsg_len > size) break;
    if (h->nlmsg_type == NLMSG_ERROR) {
      const auto* e = static_cast<const nlmsgerr*>(NLMSG_DATA(h));
      if (e->error != 0) err = -e->error;
    } else if (h->nlmsg_type == RTM_NEWLINK) {
      const auto* ifi = static_cast<const ifinfomsg*>(NLMSG_DATA(h));
      parse_link_attributes(ifi, static_cast<int>(IFLA_PAYLOAD(h)), out);
      found = true;
    }
    off += NLMSG_ALIGN(h->nlmsg_len);
  }
  if (err == 0 && !found) err = ENODEV;
  if (err != 0) {
    const auto kind = classify_setup_errno(err, false);
    throw SocketError(kind, err, describe_setup_error(kind, name, "RTM_GETLINK", err));
  }
  return out;
}

// Throws unless `name` is a real controller: libsocketcan's calls mean nothing elsewhere.
void require_controller(const std::string& name, std::string_view operation) {
  const InterfaceInfo info = query_interface(name);
  if (info.is_virtual()) {
    throw SocketError(SocketErrorKind::virtual_interface, 0,
                      describe_setup_error(SocketErrorKind::virtual_interface, name, operation, 0));
  }
  if (!info.is_can()) {
    throw SocketError(
        SocketErrorKind::not_a_can_interface, 0,
        describe_setup_error(SocketErrorKind::not_a_can_interface, name, operation, 0));
  }
}

void check_libsocketcan(int rc, const std::string& name, std::string_view operation) {
  if (rc == 0) return;
  const int err = errno != 0 ? errno : EIO;
  const auto kind = classify_setup_errno(err, false);
  throw SocketError(kind, err, describe_setup_error(kind, name, operation, err));
}

}  // namespace

InterfaceInfo query_interface(std::string_view name_view) {
  const std::string name(name_view);
  InterfaceInfo info;
  info.name = name;
  const unsigned index =
      name.empty() || name.size() >= IFNAMSIZ ? 0 : ::if_nametoindex(name.c_str());
  if (index == 0) {
    throw SocketError(SocketErrorKind::no_such_interface, ENODEV,
                      describe_setup_error(SocketErrorKind::no_such_interface, name,
                                           "looking up the interface", ENODEV));
  }
  const LinkAttributes link = query_link(name, index);
  info.kind_name = link.kind;
  info.kind = link_kind_from(link.kind, link.type == ARPHRD_CAN);
  info.up = (link.flags & IFF_UP) != 0;
  info.mtu = link.mtu;
  if (info.kind != LinkKind::can) return info;

  // A real controller: ask can-dev through libsocketcan; keep only what the driver answers.
  int state = 0;
  if (can_get_state(name.c_str(), &state) == 0) info.state = bus_state_from_kernel(state);
  can_bittiming bt{};
  if (can_get_bittiming(name.c_str(), &bt) == 0) {
    info.bit_timing = BitTiming{bt.bitrate, bt.sample_point, bt.tq};
  }
  can_berr_counter bc{};
  if (can_get_berr_counter(name.c_str(), &bc) == 0) {
    info.error_counters = ErrorCounters{bc.txerr, bc.rxerr};
  }
  std::uint32_t restart = 0;
  if (can_get_restart_ms(name.c_str(), &restart) == 0) info.restart_ms = restart;
  return info;
}

void restart_controller(std::string_view name_view) {
  const std::string name(name_view);
  require_controller(name, "restarting the controller");
  errno = 0;
  check_libsocketcan(can_do_restart(name.c_str()), name,
                     "can_do_restart (only possible while bus-off and with restart-ms 0)");
}

void set_restart_ms(std::string_view name_view, std::uint32_t restart_ms) {
  const std::string name(name_view);
  require_controller(name, "setting restart-ms");
  errno = 0;
  check_libsocketcan(can_set_restart_ms(name.c_str(), restart_ms), name,
                     "can_set_restart_ms(" + std::to_string(restart_ms) + ")");
}

void set_bitrate(std::string_view name_view, std::uint32_t bitrate_bps) {
  const std::string name(name_view);
  if (bitrate_bps == 0 || bitrate_bps > 1'000'000) {
    throw ConfigError({"CAN interface " + name, "bitrate", -1, std::to_string(bitrate_bps),
                       "1 to 1000000 (the nominal, arbitration rate)", "bit/s"});
  }
  require_controller(name, "setting the bitrate");
  errno = 0;
  check_libsocketcan(
      can_set_bitrate(name.c_str(), bitrate_bps), name,
      "can_set_bitrate(" + std::to_string(bitrate_bps) + ") (the interface must be down)");
}

}  // namespace adrc::can
