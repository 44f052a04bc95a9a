// The log thread (hil/log/record_log.hpp): the record drain takes everything the RT side pushed,
// in order, from another thread, and flushes on stop; a sink's error comes back from stop(); a
// file that cannot be created is named.
#include <gtest/gtest.h>
#include <unistd.h>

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

}  // namespace
}  // namespace adrc::hil
