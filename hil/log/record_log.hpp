// The non-RT side of the telemetry hand-off: a thread that takes the records the RT thread pushed
// into an rt::SpscQueue and hands each to every sink (the CSV file). The DDS writer has a queue of
// its own (hil/loop/telemetry_tap.hpp), so that a stalled DDS thread never costs the log a record.
//
// The thread polls the queue (it sleeps `idle_sleep`, 20 ms, when the queue is empty: 8192
// records ride out 8 s at 1 kHz, and a wake-up costs system calls), so the RT thread never waits
// for it; a full queue drops records on the RT side (SpscQueue::dropped()) in realtime, and
// makes a lockstep loop wait for the writer (hil/loop/record_push.hpp).
// stop() lets it empty the queue first and then flushes every sink. While the queue is empty it
// flushes the sinks every `kIdleFlush`, so that a killed process loses at most that much.
// A sink that fails (a full file system) is reported once on stderr when it happens and then
// left out; the drain goes on taking and counting records (health(): what was lost and why), so
// that the run and its summary go on. Not RT-safe (a normal thread, files, allocation).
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
  // Records taken but not yet written out (lost if the sink fails now).
  virtual std::uint64_t unwritten() const noexcept { return 0; }
};

// How the log went: whether a sink failed, the first error, records lost.
struct LogHealth {
  bool failed = false;
  std::string error;               // the first failure's message (names the file)
  std::uint64_t reports = 0;       // times it was reported on stderr (once)
  std::uint64_t rows_written = 0;  // records every sink took
  std::uint64_t rows_lost = 0;     // records not written because a sink had failed
};

// Unbuffered writes of a file (each write() is one system call of whole rows, so that a killed
// process never leaves half a row behind a stdio buffer); throws std::runtime_error naming the
// file on failure.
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
  std::uint64_t unwritten() const noexcept override { return rows_ - rows_written_; }
  std::uint64_t rows() const noexcept { return rows_; }

 private:
  static constexpr std::size_t kFlushBytes = 256 * 1024;
  // The buffer holds whole rows only; it goes out in one write.
  void write_out() {
    if (buffer_.empty()) return;
    file_.write(buffer_);
    buffer_.clear();
    rows_written_ = rows_;
  }
  TextFile file_;
  std::string buffer_;
  std::uint64_t rows_ = 0;
  std::uint64_t rows_written_ = 0;
};

template <class R>
class RecordDrain {
 public:
  // Starts the thread. The queue and the sinks must outlive the drain.
  RecordDrain(rt::SpscQueue<R>& queue, std::vector<RecordSink<R>*> sinks,
              std::chrono::milliseconds idle_sleep = std::chrono::milliseconds(20))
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

  static constexpr std::chrono::milliseconds kIdleFlush{200};

  // Empties the queue, flushes the sinks, joins. A sink's failure is in health(), not thrown.
  // Idempotent.
  void stop() {
    if (!thread_.joinable()) return;
    stop_.store(true, std::memory_order_release);
    thread_.join();
  }
  std::uint64_t consumed() const noexcept { return consumed_.load(std::memory_order_relaxed); }
  // Valid after stop().
  LogHealth health() const {
    LogHealth h = health_;
    h.rows_written = consumed() - h.rows_lost;
    return h;
  }

 private:
  // Runs one call on a sink; on its first failure reports it, counts what it held, drops it.
  template <class F>
  void guarded(std::size_t i, F&& call) {
    if (failed_[i]) return;
    try {
      call(*sinks_[i]);
    } catch (const std::exception& e) {
      failed_[i] = true;
      if (!health_.failed) {
        health_.failed = true;
        health_.error = e.what();
        ++health_.reports;
        std::fprintf(stderr,
                     "log: error: %s; the run goes on, records from now on are counted, not "
                     "written\n",
                     e.what());
        health_.rows_lost = sinks_[i]->unwritten();
      }
    }
  }
  void consume_all(const R& r) {
    for (std::size_t i = 0; i < sinks_.size(); ++i) {
      guarded(i, [&](RecordSink<R>& s) { s.consume(r); });
    }
  }
  void flush_all() {
    for (std::size_t i = 0; i < sinks_.size(); ++i) {
      guarded(i, [](RecordSink<R>& s) { s.flush(); });
    }
  }
  void body() {
    R r;
    auto last_flush = std::chrono::steady_clock::now();
    bool dirty = false;
    for (;;) {
      const bool stopping = stop_.load(std::memory_order_acquire);
      bool any = false;
      while (queue_.try_pop(r)) {
        any = true;
        dirty = true;
        const bool was_failed = health_.failed;
        consume_all(r);
        consumed_.fetch_add(1, std::memory_order_relaxed);
        if (was_failed) ++health_.rows_lost;
      }
      if (stopping) break;  // the queue was emptied after the stop request was seen
      if (!any) {
        const auto now = std::chrono::steady_clock::now();
        if (dirty && now - last_flush >= kIdleFlush) {
          flush_all();
          last_flush = now;
          dirty = false;
        }
        std::this_thread::sleep_for(idle_sleep_);
      }
    }
    flush_all();
  }

  rt::SpscQueue<R>& queue_;
  std::vector<RecordSink<R>*> sinks_;
  std::chrono::milliseconds idle_sleep_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> consumed_{0};
  std::vector<bool> failed_ = std::vector<bool>(sinks_.size(), false);
  LogHealth health_;
  std::thread thread_;
};

}  // namespace adrc::hil
