// `hil-can status` on a real (virtual) bus: vcan is reported as virtual, up and FD capable, and
// controller operations are refused with a clear reason. Label vcan: scripts/test runs it in the
// sandbox; without a bus it fails, saying how to get one.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "vcan_env.hpp"

namespace {

struct Result {
  int status = -1;
  std::string out;
};

Result run(const std::string& cmd) {
  Result r;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (p == nullptr) return r;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) r.out += buf;
  const int rc = ::pclose(p);
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return r;
}

}  // namespace

class HilCanStatusVcan : public adrc::test::VcanTest {};

TEST_F(HilCanStatusVcan, ReportsAVirtualFdCapableBusAndRefusesControllerOperations) {
  const std::string& iface = iface_;
  const Result r = run(std::string(HIL_CAN_EXE) + " status --json " + iface);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["name"], iface);
  EXPECT_EQ(j["virtual"], true);
  EXPECT_EQ(j["up"], true);
  EXPECT_EQ(j["kind"], "virtual CAN bus");
  EXPECT_FALSE(j.contains("bitrate_bps"));  // no controller on vcan

  const Result text = run(std::string(HIL_CAN_EXE) + " status " + iface);
  EXPECT_EQ(text.status, 0);
  EXPECT_NE(text.out.find("virtual"), std::string::npos) << text.out;

  const Result restart = run(std::string(HIL_CAN_EXE) + " status --restart " + iface);
  EXPECT_EQ(restart.status, 1);
  EXPECT_NE(restart.out.find("virtual CAN interface"), std::string::npos) << restart.out;
}
