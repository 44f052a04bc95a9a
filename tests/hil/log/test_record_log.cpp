// The log thread (hil/log/record_log.hpp): the record drain takes everything the RT side pushed,
// in order, from another thread, and flushes on stop; a sink's error comes back from stop(); a
// file that cannot be created is named.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "hil/log/csv.hpp"
#include "hil/log/record_log.hpp"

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
    EXPECT_GE(sink.flushes, 1);  // on stop, and while idle
    const std::vector<PlantRecord> back = read_records<PlantRecord>(CsvTable::read(path.string()));
    EXPECT_EQ(back.size(), 20000u);
    EXPECT_EQ(back.back().step, 19999u);
    std::filesystem::remove(path);
  }
}

TEST(RecordDrain, ASinkErrorIsKeptInTheHealthNotThrown) {
  struct Failing final : RecordSink<PlantRecord> {
    int calls = 0;
    void consume(const PlantRecord&) override {
      ++calls;
      throw std::runtime_error("disk full");
    }
    void flush() override {}
  };
  rt::SpscQueue<PlantRecord> q(4);
  Failing sink;
  RecordDrain<PlantRecord> drain(q, {&sink}, std::chrono::milliseconds(1));
  q.try_push(PlantRecord{});
  q.try_push(PlantRecord{});
  EXPECT_NO_THROW(drain.stop());
  EXPECT_EQ(sink.calls, 1);  // left out after its failure
  EXPECT_TRUE(drain.health().failed);
  EXPECT_EQ(drain.health().error, "disk full");
  EXPECT_EQ(drain.health().rows_lost, 1u);  // the second record (the first it never counted)
}

TEST(TextFile, AFileThatCannotBeCreatedIsNamed) {
  try {
    TextFile f("/nonexistent-dir/x.csv");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.csv"), std::string::npos);
  }
}

// Issue 12.5: a log file that cannot be written (a full file system: /dev/full) is reported once,
// when it happens, and the drain goes on taking (and counting) records; stop() does not throw.
TEST(RecordDrain, AFullDiskIsReportedOnceAndCountingGoesOn) {
  rt::SpscQueue<ControllerRecord> q(64);
  CsvSink<ControllerRecord> csv("/dev/full");
  RecordDrain<ControllerRecord> drain(q, {&csv}, std::chrono::milliseconds(1));
  ControllerRecord r{};
  for (std::uint64_t k = 0; k < 5000; ++k) {  // well past one write-out of the buffer
    r.seq = k;
    while (!q.try_push(r)) std::this_thread::yield();
  }
  EXPECT_NO_THROW(drain.stop());
  EXPECT_EQ(drain.consumed(), 5000u);
  const LogHealth h = drain.health();
  EXPECT_TRUE(h.failed);
  EXPECT_NE(h.error.find("/dev/full"), std::string::npos) << h.error;
  EXPECT_EQ(h.reports, 1u);
  EXPECT_GT(h.rows_lost, 0u);
  EXPECT_EQ(h.rows_written + h.rows_lost, 5000u);
}

// Issue 12.6: a writer killed by SIGKILL leaves only whole rows in its file (no row cut at a
// buffer boundary), and what it wrote some time ago is on disk (flushed while idle).
TEST(CsvSink, ASigkilledWriterLeavesOnlyWholeRows) {
  const auto path = temp_file("killed.csv");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    rt::SpscQueue<ControllerRecord> q(256);
    CsvSink<ControllerRecord> csv(path.string());
    RecordDrain<ControllerRecord> drain(q, {&csv}, std::chrono::milliseconds(1));
    ControllerRecord r{};
    r.t_s = 0.123456789;
    for (std::uint64_t k = 0; k < 3000; ++k) {  // a few MiB: past the write-out size
      r.seq = k;
      while (!q.try_push(r)) std::this_thread::yield();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // idle: flushed by now
    ::raise(SIGKILL);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(s.back(), '\n') << "cut mid-row after " << s.size() << " bytes";
  const CsvTable t = CsvTable::parse(s, path.string());
  EXPECT_EQ(t.dropped_rows(), 0u);
  EXPECT_EQ(t.rows(), 3000u);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace adrc::hil
