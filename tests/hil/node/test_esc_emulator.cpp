// The emulated ESCs (hil/node/esc_emulator.hpp): AM32's arming and command-timeout behaviour.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "hil/node/esc_emulator.hpp"

namespace adrc::hil {
namespace {

namespace dc = can::dronecan;
constexpr std::int64_t kMs = 1'000'000;

dc::RawCommand raw(std::initializer_list<int> values) {
  dc::RawCommand c;
  for (int v : values) c.cmd[c.count++] = v;
  return c;
}

TEST(EscBank, IgnoresCommandsUntilArmingStatus255) {
  EscBank escs;
  escs.on_raw_command(raw({1000, 2000, 3000, 4000}), 0);
  EXPECT_EQ(escs.output(1 * kMs), (std::array<int, 4>{0, 0, 0, 0}));
  EXPECT_EQ(escs.esc(0).ignored_disarmed, 1u);
  // Any status but 255 does not arm (1, 127, 254 are "partially armed" in DSDL terms).
  for (int status : {0, 1, 127, 254}) {
    escs.on_arming_status(static_cast<std::uint8_t>(status), 2 * kMs);
    escs.on_raw_command(raw({1000, 2000, 3000, 4000}), 2 * kMs);
    EXPECT_EQ(escs.output(3 * kMs), (std::array<int, 4>{0, 0, 0, 0})) << status;
  }
  escs.on_arming_status(255, 4 * kMs);
  EXPECT_TRUE(escs.any_armed());
  // Arming alone commands nothing: the old, ignored command is not applied.
  EXPECT_EQ(escs.output(4 * kMs), (std::array<int, 4>{0, 0, 0, 0}));
  escs.on_raw_command(raw({1000, 2000, 3000, 4000}), 5 * kMs);
  EXPECT_EQ(escs.output(5 * kMs), (std::array<int, 4>{1000, 2000, 3000, 4000}));
}

TEST(EscBank, AnEscPoweredOffHearsNothingAndComesBackDisarmedAsAfterABoot) {
  EscBank escs;
  escs.on_arming_status(255, 0);
  escs.on_raw_command(raw({1000, 2000, 3000, 4000}), 1 * kMs);
  // ESC 2 off (an esc_reboot fault): no output, deaf to commands and arming.
  escs.set_powered(2, false);
  escs.on_raw_command(raw({1000, 2000, 3000, 4000}), 2 * kMs);
  escs.on_arming_status(255, 2 * kMs);
  EXPECT_EQ(escs.output(3 * kMs), (std::array<int, 4>{1000, 2000, 0, 4000}));
  EXPECT_EQ(escs.esc(2).ignored_off, 2u);
  EXPECT_TRUE(escs.esc(2).off);
  // Powered again: disarmed with no command until the next ArmingStatus 255.
  escs.set_powered(2, true);
  EXPECT_EQ(escs.esc(2).reboots, 1u);
  EXPECT_FALSE(escs.esc(2).armed);
  escs.on_raw_command(raw({1000, 2000, 3000, 4000}), 4 * kMs);
  EXPECT_EQ(escs.output(4 * kMs), (std::array<int, 4>{1000, 2000, 0, 4000}));
  escs.on_arming_status(255, 5 * kMs);
  escs.on_raw_command(raw({1000, 2000, 3000, 4000}), 5 * kMs);
  EXPECT_EQ(escs.output(5 * kMs), (std::array<int, 4>{1000, 2000, 3000, 4000}));
}

TEST(EscBank, GoesToZeroOneTimeoutAfterTheLastCommandOverAGridOfTimeouts) {
  for (std::int64_t timeout_ms : {1, 10, 250, 1000}) {
    EscConfig cfg;
    cfg.command_timeout_ns = timeout_ms * kMs;
    EscBank escs(cfg);
    escs.on_arming_status(255, 0);
    escs.on_raw_command(raw({500, 600, 700, 800}), 10 * kMs);
    // Then the output holds up to and including the timeout, and is zero one ns beyond it.
    EXPECT_EQ(escs.output(10 * kMs + timeout_ms * kMs)[3], 800) << timeout_ms;
    EXPECT_EQ(escs.output(10 * kMs + timeout_ms * kMs + 1), (std::array<int, 4>{0, 0, 0, 0}));
    EXPECT_EQ(escs.esc(0).timeouts, 1u);
    EXPECT_TRUE(escs.esc(0).armed);  // still armed: the next command applies
    escs.on_raw_command(raw({1, 2, 3, 4}), 20 * kMs + timeout_ms * kMs);
    EXPECT_EQ(escs.output(20 * kMs + timeout_ms * kMs), (std::array<int, 4>{1, 2, 3, 4}));
    EXPECT_EQ(escs.esc(0).timeouts, 1u);
  }
}

TEST(EscBank, DisarmZeroesAtOnceAndCommandsAreIgnoredAgain) {
  EscBank escs;
  escs.on_arming_status(255, 0);
  escs.on_raw_command(raw({8191, 8191, 8191, 8191}), 1 * kMs);
  escs.on_arming_status(0, 2 * kMs);
  EXPECT_EQ(escs.output(2 * kMs), (std::array<int, 4>{0, 0, 0, 0}));
  escs.on_raw_command(raw({8191, 8191, 8191, 8191}), 3 * kMs);
  EXPECT_EQ(escs.output(3 * kMs), (std::array<int, 4>{0, 0, 0, 0}));
  EXPECT_EQ(escs.esc(2).disarms, 1u);
  EXPECT_EQ(escs.esc(2).arms, 1u);
}

TEST(EscBank, ForwardOnlyAndShortCommandsAddressOnlyTheirESCs) {
  EscBank escs;
  escs.on_arming_status(255, 0);
  escs.on_raw_command(raw({-8192, 9000, 100, 200}), 1 * kMs);
  EXPECT_EQ(escs.output(1 * kMs), (std::array<int, 4>{0, 8191, 100, 200}));
  // Two entries: ESCs 2 and 3 keep their last command (and will time out), 0 and 1 take theirs.
  escs.on_raw_command(raw({10, 20}), 100 * kMs);
  EXPECT_EQ(escs.output(100 * kMs), (std::array<int, 4>{10, 20, 100, 200}));
  EXPECT_EQ(escs.output(251 * kMs + 1), (std::array<int, 4>{10, 20, 0, 0}));
}

TEST(EscBank, FewerESCsAndNoArmingRequired) {
  EscConfig cfg;
  cfg.count = 2;
  cfg.require_arming = false;
  EscBank escs(cfg);
  escs.on_raw_command(raw({1, 2, 3, 4}), 0);
  EXPECT_EQ(escs.output(0), (std::array<int, 4>{1, 2, 0, 0}));
  escs.on_arming_status(0, 0);  // ignored without require_arming
  EXPECT_EQ(escs.output(0), (std::array<int, 4>{1, 2, 0, 0}));
}

TEST(EscBank, RejectsBadConfigurations) {
  for (auto set : {+[](EscConfig& c) { c.count = 0; }, +[](EscConfig& c) { c.count = 5; },
                   +[](EscConfig& c) { c.command_timeout_ns = 0; },
                   +[](EscConfig& c) { c.command_timeout_ns = 11'000'000'000; }}) {
    EscConfig cfg;
    set(cfg);
    EXPECT_THROW(EscBank{cfg}, std::invalid_argument);
  }
}

}  // namespace
}  // namespace adrc::hil
