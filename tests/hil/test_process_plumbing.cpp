// The processes' plumbing (hil/record_log.hpp, hil/shutdown.hpp, hil/child_process.hpp): the
// record drain takes everything the RT side pushed, in order, from another thread, and flushes
// on stop; the blocked stop signals are taken by wait(); a child's exit code and signal.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "hil/child_process.hpp"
#include "hil/csv.hpp"
#include "hil/record_log.hpp"
#include "hil/shutdown.hpp"

namespace adrc::hil {
namespace {

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("adrc-hil-unit-" + std::to_string(::getpid()) + "-" + name);
}

// A sink that keeps what it gets.
struct Collect final : RecordSink<PlantRecord> {
  std::vector<std::uint64_t> steps;
  int flushes = 0;
  void consume(const PlantRecord& r) override { steps.push_back(r.step); }
  void flush() override { ++flushes; }
};

TEST(RecordDrain, TakesEveryRecordInOrderFromAnotherThreadAndFlushesOnStop) {
  for (std::size_t capacity : {16u, 1024u}) {
    rt::SpscQueue<PlantRecord> q(capacity);
    Collect sink;
    const auto path = temp_file("drain.csv");
    std::uint64_t pushed = 0;
    {
      CsvSink<PlantRecord> csv(path.string());
      RecordDrain<PlantRecord> drain(q, {&sink, &csv}, std::chrono::milliseconds(1));
      std::thread producer([&] {
        PlantRecord r;
        for (std::uint64_t k = 0; k < 20000; ++k) {
          r.step = k;
          while (!q.try_push(r)) std::this_thread::yield();  // the test waits; the RT side drops
          ++pushed;
        }
      });
      producer.join();
      drain.stop();
      EXPECT_EQ(drain.consumed(), 20000u);
    }
    ASSERT_EQ(sink.steps.size(), 20000u) << capacity;
    for (std::uint64_t k = 0; k < sink.steps.size(); ++k) ASSERT_EQ(sink.steps[k], k);
    EXPECT_EQ(sink.flushes, 1);
    const std::vector<PlantRecord> back = read_records<PlantRecord>(CsvTable::read(path.string()));
    EXPECT_EQ(back.size(), 20000u);
    EXPECT_EQ(back.back().step, 19999u);
    std::filesystem::remove(path);
  }
}

TEST(RecordDrain, ASinkErrorIsRethrownByStop) {
  struct Failing final : RecordSink<PlantRecord> {
    void consume(const PlantRecord&) override { throw std::runtime_error("disk full"); }
    void flush() override {}
  };
  rt::SpscQueue<PlantRecord> q(4);
  Failing sink;
  RecordDrain<PlantRecord> drain(q, {&sink}, std::chrono::milliseconds(1));
  q.try_push(PlantRecord{});
  EXPECT_THROW(drain.stop(), std::runtime_error);
}

TEST(TextFile, AFileThatCannotBeCreatedIsNamed) {
  try {
    TextFile f("/nonexistent-dir/x.csv");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.csv"), std::string::npos);
  }
}

TEST(ShutdownSignals, BlockedSignalsAreTakenByWait) {
  ShutdownSignals signals;
  EXPECT_FALSE(signals.wait(std::chrono::milliseconds(10)));
  for (int s : {SIGTERM, SIGINT, SIGHUP}) {
    ::kill(::getpid(), s);  // blocked: pending, not delivered
    const std::optional<int> got = signals.wait(std::chrono::milliseconds(1000));
    ASSERT_TRUE(got);
    EXPECT_EQ(*got, s);
  }
  EXPECT_STREQ(ShutdownSignals::name(SIGTERM), "SIGTERM");
}

TEST(ChildProcess, ExitCodesSignalsOutputAndAMissingProgram) {
  const auto out = temp_file("child.log");
  {
    ChildProcess p({"/bin/sh", "-c", "echo to-out; echo to-err >&2; exit 3"}, out.string());
    EXPECT_EQ(p.wait_for(std::chrono::seconds(10)), 3);
  }
  std::ifstream in(out);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("to-out"), std::string::npos);
  EXPECT_NE(text.str().find("to-err"), std::string::npos);
  EXPECT_EQ(tail_lines(out.string(), 1), "to-err\n");
  {
    // The launcher blocks SIGTERM; the child must not inherit that.
    ShutdownSignals blocked;
    ChildProcess p({"/bin/sleep", "30"}, out.string());
    EXPECT_FALSE(p.wait_for(std::chrono::milliseconds(50)));
    p.signal(SIGTERM);
    EXPECT_EQ(p.wait_for(std::chrono::seconds(10)), 128 + SIGTERM);
  }
  EXPECT_THROW(ChildProcess({"/nonexistent/program"}, out.string()), std::runtime_error);
  std::filesystem::remove(out);
}

}  // namespace
}  // namespace adrc::hil
