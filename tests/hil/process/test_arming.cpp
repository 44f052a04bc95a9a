// hil-controller's arming rule for real hardware (hil/process/programs.hpp): esc actuation on a
// real (not virtual) CAN interface only with --arm. The rule is pure; the interface kind comes
// from can::query_interface (vcan in every test here: no real CAN controller on this machine).
#include <gtest/gtest.h>

#include <string>

#include "hil/process/programs.hpp"

namespace adrc::hil {
namespace {

TEST(RealBusArming, EscActuationOnARealInterfaceNeedsArm) {
  const std::string no = real_bus_arming_refusal("can0", true, true, false);
  EXPECT_NE(no.find("can0 is a real CAN interface"), std::string::npos) << no;
  EXPECT_NE(no.find("without --arm"), std::string::npos) << no;
  EXPECT_NE(no.find("remove the propellers"), std::string::npos) << no;
  EXPECT_EQ(real_bus_arming_refusal("can0", true, true, true), "");
}

TEST(RealBusArming, VirtualInterfacesAndTorqueActuationNeedNothing) {
  EXPECT_EQ(real_bus_arming_refusal("vcan0", true, false, false), "");
  EXPECT_EQ(real_bus_arming_refusal("can0", false, true, false), "");  // no motor is commanded
}

}  // namespace
}  // namespace adrc::hil
