// The non-RT side of the telemetry hand-off: a thread that takes the records the RT thread pushed
// into an rt::SpscQueue and hands each to every sink (the CSV file). The DDS writer has a queue of
// its own (hil/loop/telemetry_tap.hpp), so that a stalled DDS thread never costs the log a record.
//
// The thread polls the queue (it sleeps `idle_sleep` when the queue is empty), so the RT thread
// never waits for it; a full queue drops records on the RT side (SpscQueue::dropped()).
// stop() lets it empty the queue first and then flushes every sink. Not RT-safe (a normal
// thread, files, allocation).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "hil/log/csv.hpp"
#include "rt/spsc_queue.hpp"

namespace adrc::hil {

template <class R>
class RecordSink {
 public:
  virtual ~RecordSink() = default;
  virtual void consume(const R& record) = 0;
  virtual void flush() = 0;
};

// Buffered writes of a file; throws std::runtime_error naming the file on failure.
class TextFile {
 public:
  explicit TextFile(const std::string& path);
  ~TextFile();
  TextFile(const TextFile&) = delete;
  TextFile& operator=(const TextFile&) = delete;
  void write(const std::string& text);
  void flush();
  void close();
  const std::string& path() const noexcept { return path_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
};

// Writes R's CSV (hil/log/csv.hpp): the header at construction, a row per record.
template <class R>
class CsvSink final : public RecordSink<R> {
 public:
  explicit CsvSink(const std::string& path) : file_(path) {
    buffer_.reserve(kFlushBytes + 4096);
    buffer_ = csv_header<R>();
  }
  void consume(const R& record) override {
    append_csv_row(record, buffer_);
    ++rows_;
    if (buffer_.size() >= kFlushBytes) write_out();
  }
  void flush() override {
    write_out();
    file_.flush();
  }
  std::uint64_t rows() const noexcept { return rows_; }

 private:
  static constexpr std::size_t kFlushBytes = 1 << 20;
  void write_out() {
    file_.write(buffer_);
    buffer_.clear();
  }
  TextFile file_;
  std::string buffer_;
  std::uint64_t rows_ = 0;
};

template <class R>
class RecordDrain {
 public:
  // Starts the thread. The queue and the sinks must outlive the drain.
  RecordDrain(rt::SpscQueue<R>& queue, std::vector<RecordSink<R>*> sinks,
              std::chrono::milliseconds idle_sleep = std::chrono::milliseconds(5))
      : queue_(queue), sinks_(std::move(sinks)), idle_sleep_(idle_sleep) {
    thread_ = std::thread([this] { body(); });
  }
  RecordDrain(const RecordDrain&) = delete;
  RecordDrain& operator=(const RecordDrain&) = delete;
  ~RecordDrain() {
    try {
      stop();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "log writer: %s\n", e.what());
    }
  }

  // Empties the queue, flushes the sinks, joins; rethrows a sink's error. Idempotent.
  void stop() {
    if (!thread_.joinable()) return;
    stop_.store(true, std::memory_order_release);
    thread_.join();
    if (error_) std::rethrow_exception(error_);
  }
  std::uint64_t consumed() const noexcept { return consumed_.load(std::memory_order_relaxed); }

 private:
  void body() {
    try {
      R r;
      for (;;) {
        const bool stopping = stop_.load(std::memory_order_acquire);
        bool any = false;
        while (queue_.try_pop(r)) {
          any = true;
          for (RecordSink<R>* s : sinks_) s->consume(r);
          consumed_.fetch_add(1, std::memory_order_relaxed);
        }
        if (stopping) break;  // the queue was emptied after the stop request was seen
        if (!any) std::this_thread::sleep_for(idle_sleep_);
      }
      for (RecordSink<R>* s : sinks_) s->flush();
    } catch (...) {
      error_ = std::current_exception();
    }
  }

  rt::SpscQueue<R>& queue_;
  std::vector<RecordSink<R>*> sinks_;
  std::chrono::milliseconds idle_sleep_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> consumed_{0};
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace adrc::hil
