// rt::StopSignals (rt/stop_signals.hpp): SIGINT / SIGTERM / SIGHUP are blocked, so a signal sent
// to the process stays pending until wait() or requested() takes it from the signalfd, in any
// thread; a thread created afterwards does not take it either.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <thread>

#include "rt/stop_signals.hpp"

namespace adrc::rt {
namespace {

using namespace std::chrono_literals;

TEST(StopSignals, BlockedSignalsAreTakenByWait) {
  StopSignals signals;
  EXPECT_FALSE(signals.wait(10ms));
  EXPECT_FALSE(signals.requested());
  for (int s : {SIGTERM, SIGINT, SIGHUP}) {
    ::kill(::getpid(), s);  // blocked: pending, not delivered
    const std::optional<int> got = signals.wait(1000ms);
    ASSERT_TRUE(got);
    EXPECT_EQ(*got, s);
  }
  EXPECT_STREQ(StopSignals::name(SIGTERM), "SIGTERM");
  EXPECT_STREQ(StopSignals::name(SIGHUP), "SIGHUP");
}

TEST(StopSignals, RequestedStaysTrueOnceASignalCameAndTheFdIsPollable) {
  StopSignals signals;
  pollfd p{signals.fd(), POLLIN, 0};
  EXPECT_EQ(::poll(&p, 1, 0), 0);
  // Sent from another thread (created after the mask was set): still taken here.
  std::thread([] { ::kill(::getpid(), SIGTERM); }).join();
  EXPECT_EQ(::poll(&p, 1, 1000), 1);
  EXPECT_TRUE(signals.requested());
  EXPECT_TRUE(signals.requested());  // a stop asked for stays asked for
}

}  // namespace
}  // namespace adrc::rt
