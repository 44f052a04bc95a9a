/* can_echo: the "how fast can anything answer on this bus" baseline for bench/hil/can_rtt.
 *
 * A minimal SocketCAN program with no project code: it waits for the second half of each IMU
 * sample (bench.ImuAttitude, standard ID 0x081; docs/protocol.md) and at once sends a
 * bench.TorqueCommand (0x0C0) with zero torque, not armed, carrying the sample's counter (byte 6).
 * A blocking read() on a raw socket filtered to that one ID, then one write(): nothing else.
 *
 *   can_echo [-i IFACE] [-p PRIO] [-n COUNT] [-t SECONDS] [-q]
 *
 *   -i IFACE    CAN interface (default $ADRC_CAN_IFACE, else vcan0)
 *   -p PRIO     SCHED_FIFO priority 1..99, and mlockall (default 0: SCHED_OTHER, no locking);
 *               refused by the system: a warning, and it runs anyway
 *   -n COUNT    exit after answering COUNT frames (default 0: until SIGINT / SIGTERM)
 *   -t SECONDS  exit after this long (default 0: no limit)
 *   -q          no summary line on exit
 *
 * Prints "can_echo: ready on IFACE" on stdout once the socket is bound (a harness waits for it),
 * and "can_echo: answered N, send failures M" on stderr at exit.
 * Exit status: 0 when stopped by COUNT, time or signal; 1 on a socket error; 2 on bad usage.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <unistd.h>

enum { kImuAttitudeId = 0x081, kTorqueCommandId = 0x0C0, kCounterByte = 6 };

static volatile sig_atomic_t g_stop = 0;
static void on_signal(int signo) {
  (void)signo;
  g_stop = 1;
}

static void usage(const char* argv0) {
  fprintf(stderr, "usage: %s [-i IFACE] [-p PRIO 1..99] [-n COUNT] [-t SECONDS] [-q]\n", argv0);
}

/* Parses a non-negative integer no larger than max; -1 when it is not one. */
static long parse_count(const char* s, long max) {
  char* end = NULL;
  errno = 0;
  const long v = strtol(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0' || v < 0 || v > max) return -1;
  return v;
}

static void go_realtime(int prio) {
  struct sched_param sp;
  memset(&sp, 0, sizeof(sp));
  sp.sched_priority = prio;
  if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
    fprintf(stderr, "can_echo: warning: SCHED_FIFO %d refused (%s), running SCHED_OTHER\n", prio,
            strerror(errno));
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    fprintf(stderr, "can_echo: warning: mlockall refused (%s)\n", strerror(errno));
}

static int open_socket(const char* iface) {
  const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) {
    fprintf(stderr, "can_echo: socket(PF_CAN): %s (no SocketCAN here? scripts/vcan-sandbox)\n",
            strerror(errno));
    return -1;
  }
  const struct can_filter filter = {kImuAttitudeId, CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_SFF_MASK};
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, &filter, sizeof(filter)) != 0) {
    fprintf(stderr, "can_echo: CAN_RAW_FILTER: %s\n", strerror(errno));
    close(fd);
    return -1;
  }
  struct sockaddr_can addr;
  memset(&addr, 0, sizeof(addr));
  addr.can_family = AF_CAN;
  addr.can_ifindex = (int)if_nametoindex(iface);
  if (addr.can_ifindex == 0 || bind(fd, (struct sockaddr*)&addr, sizeof(addr)) != 0) {
    fprintf(stderr, "can_echo: interface '%s': %s\n", iface, strerror(errno));
    close(fd);
    return -1;
  }
  return fd;
}

int main(int argc, char** argv) {
  const char* iface = getenv("ADRC_CAN_IFACE");
  if (iface == NULL || *iface == '\0') iface = "vcan0";
  long prio = 0, count = 0, seconds = 0;
  int quiet = 0, opt;
  while ((opt = getopt(argc, argv, "i:p:n:t:qh")) != -1) {
    switch (opt) {
      case 'i':
        iface = optarg;
        break;
      case 'p':
        prio = parse_count(optarg, 99);
        break;
      case 'n':
        count = parse_count(optarg, 1000000000L);
        break;
      case 't':
        seconds = parse_count(optarg, 86400);
        break;
      case 'q':
        quiet = 1;
        break;
      case 'h':
        usage(argv[0]);
        return 0;
      default:
        usage(argv[0]);
        return 2;
    }
    if (prio < 0 || count < 0 || seconds < 0) {
      fprintf(stderr, "can_echo: bad value '%s' for -%c\n", optarg, opt);
      usage(argv[0]);
      return 2;
    }
  }
  if (optind != argc) {
    usage(argv[0]);
    return 2;
  }

  /* No SA_RESTART: a signal or the alarm ends the blocking read with EINTR. */
  struct sigaction sa;
  memset(&sa, 0, sizeof(sa));
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  sigaction(SIGALRM, &sa, NULL);

  const int fd = open_socket(iface);
  if (fd < 0) return 1;
  if (prio > 0) go_realtime((int)prio);
  printf("can_echo: ready on %s\n", iface);
  fflush(stdout);
  if (seconds > 0) alarm((unsigned)seconds);

  struct can_frame in, out;
  memset(&out, 0, sizeof(out));
  out.can_id = kTorqueCommandId;
  out.can_dlc = 8; /* zero torque, imu_counter, flags 0 (not armed) */
  long answered = 0, failures = 0;
  int status = 0;
  while (!g_stop && (count == 0 || answered < count)) {
    const ssize_t n = read(fd, &in, sizeof(in));
    if (n < 0) {
      if (errno == EINTR) continue;
      fprintf(stderr, "can_echo: read: %s\n", strerror(errno));
      status = 1;
      break;
    }
    if (n != (ssize_t)sizeof(in) || in.can_dlc != 8) continue; /* not a valid ImuAttitude */
    out.data[kCounterByte] = in.data[kCounterByte];
    if (write(fd, &out, sizeof(out)) == (ssize_t)sizeof(out))
      ++answered;
    else
      ++failures;
  }
  if (!quiet) fprintf(stderr, "can_echo: answered %ld, send failures %ld\n", answered, failures);
  close(fd);
  return status;
}
