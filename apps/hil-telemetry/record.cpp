// hil-telemetry record FILE.csv: one row per Telemetry sample, joined with the PlantTruth
// sample nearest in stamp_ns (dds/truth_join.hpp). Columns: the Telemetry fields
// (dds/sample_fields.hpp), latency_us (DDS source timestamp to reception), truth_dt_us
// (truth stamp - telemetry stamp, empty when not joined), then truth_<PlantTruth fields>.
// EscStatus samples go to a second file (--esc-file, default FILE-esc.csv), one row per sample as
// it arrives (the EscStatus fields, then latency_us), created with the first sample.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include "commands.hpp"
#include "common/errno_text.hpp"
#include "dds/sample_fields.hpp"
#include "dds/stream_stats.hpp"
#include "dds/truth_join.hpp"
#include "rt/clock.hpp"
#include "subscription.hpp"

namespace adrc::tools {

namespace {

constexpr auto kPollTimeout = std::chrono::milliseconds(20);
constexpr std::int64_t kFlushPeriod_ns = 1'000'000'000;

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

// A buffered output file: written out when the buffer is full and at flush().
class CsvFile {
 public:
  explicit CsvFile(const std::string& path)
      : buffer_(1 << 20), file_(std::fopen(path.c_str(), "w")) {
    if (!file_) {
      throw std::runtime_error("cannot open '" + path + "' for writing: " + errno_text(errno));
    }
    // glibc ignores the size without a buffer.
    std::setvbuf(file_.get(), buffer_.data(), _IOFBF, buffer_.size());
  }
  void put(const std::string& line) {
    if (std::fwrite(line.data(), 1, line.size(), file_.get()) != line.size()) {
      throw std::runtime_error("write failed: " + errno_text(errno));
    }
  }
  void flush() {
    if (std::fflush(file_.get()) != 0)
      throw std::runtime_error("write failed: " + errno_text(errno));
  }

 private:
  std::vector<char> buffer_;  // outlives file_ (declared first, destroyed last)
  std::unique_ptr<std::FILE, FileCloser> file_;
};

class CsvWriter {
 public:
  explicit CsvWriter(const std::string& path) : file_(path) {
    line_ = dds::csv_header<dds::Telemetry>() + ",latency_us,truth_dt_us," +
            dds::csv_header<dds::PlantTruth>("truth_") + "\n";
    file_.put(line_);
  }
  void row(const dds::PendingTelemetry& p, const dds::PlantTruth* truth) {
    line_.clear();
    dds::append_csv_row(line_, p.sample);
    char buf[64];
    std::snprintf(buf, sizeof(buf), ",%.3f,", static_cast<double>(p.latency_ns) * 1e-3);
    line_ += buf;
    if (truth != nullptr) {
      std::snprintf(buf, sizeof(buf), "%.3f,",
                    static_cast<double>(truth->stamp_ns - p.sample.stamp_ns) * 1e-3);
      line_ += buf;
      dds::append_csv_row(line_, *truth);
    } else {
      line_ += ",";
      dds::append_csv_empty<dds::PlantTruth>(line_);
    }
    line_ += "\n";
    file_.put(line_);
    ++rows_;
  }
  void flush() { file_.flush(); }
  std::uint64_t rows() const noexcept { return rows_; }

 private:
  CsvFile file_;
  std::string line_;
  std::uint64_t rows_ = 0;
};

// The EscStatus file, opened at its first row (no ESC telemetry: no file).
class EscCsvWriter {
 public:
  explicit EscCsvWriter(std::string path) : path_(std::move(path)) {}
  void row(const dds::EscStatus& e, std::int64_t latency_ns) {
    if (!file_) {
      file_.emplace(path_);
      file_->put(dds::csv_header<dds::EscStatus>() + ",latency_us\n");
    }
    line_.clear();
    dds::append_csv_row(line_, e);
    char buf[32];
    std::snprintf(buf, sizeof(buf), ",%.3f\n", static_cast<double>(latency_ns) * 1e-3);
    line_ += buf;
    file_->put(line_);
    ++rows_;
  }
  void flush() {
    if (file_) file_->flush();
  }
  std::uint64_t rows() const noexcept { return rows_; }
  const std::string& path() const noexcept { return path_; }

 private:
  std::string path_;
  std::optional<CsvFile> file_;
  std::string line_;
  std::uint64_t rows_ = 0;
};

struct RecordSink : SinkBase {
  using SinkBase::on;
  RecordSink(const dds::JoinOptions& join, EscCsvWriter& esc_csv) : joiner(join), esc(esc_csv) {}
  dds::TruthJoiner joiner;
  std::map<std::uint16_t, dds::SequenceTracker> seq;  // per vehicle
  std::uint64_t telemetry_received = 0;
  std::int64_t first_rx_ns = 0;
  std::int64_t last_rx_ns = 0;

  void on(const dds::Telemetry& t, const Rx& rx) {
    if (telemetry_received++ == 0) first_rx_ns = rx.mono_ns;
    last_rx_ns = rx.mono_ns;
    seq[t.vehicle_id].add(t.sample_seq);
    joiner.add_telemetry(t, rx.mono_ns, rx.latency_ns());
  }
  void on(const dds::PlantTruth& t, const Rx&) { joiner.add_truth(t); }
  void on(const dds::EscStatus& e, const Rx& rx) { esc.row(e, rx.latency_ns()); }
  EscCsvWriter& esc;
};

std::string default_esc_file(const std::string& file) {
  const std::string ext = ".csv";
  if (file.size() > ext.size() && file.compare(file.size() - ext.size(), ext.size(), ext) == 0) {
    return file.substr(0, file.size() - ext.size()) + "-esc.csv";
  }
  return file + "-esc.csv";
}

}  // namespace

int run_record(const RecordOptions& o, rt::StopSignals& stop) {
  const TopicSelection topics{.telemetry = true, .truth = true, .esc = true};
  const dds::BusConfig config = o.common.bus.resolve(topic_use(topics));
  dds::JoinOptions join;
  join.tolerance_ns = static_cast<std::int64_t>(o.join_tolerance_ms * 1e6);
  join.hold_ns = static_cast<std::int64_t>(o.hold_ms * 1e6);
  Subscription sub(config, topics, vehicle_filter(o.common));
  CsvWriter csv(o.file);
  EscCsvWriter esc_csv(o.esc_file.empty() ? default_esc_file(o.file) : o.esc_file);
  RecordSink sink(join, esc_csv);
  std::fprintf(stderr, "hil-telemetry record: %s -> %s, EscStatus -> %s (%s)\n",
               sub.topic_list().c_str(), o.file.c_str(), esc_csv.path().c_str(),
               dds::describe_bus(config).c_str());

  const std::int64_t start_ns = rt::monotonic_now_ns();
  const auto timeout_ns = static_cast<std::int64_t>(o.common.timeout_s * 1e9);
  const auto duration_ns = static_cast<std::int64_t>(o.common.duration_s * 1e9);
  const auto idle_ns = static_cast<std::int64_t>(o.idle_stop_s * 1e9);
  std::int64_t last_flush_ns = start_ns;
  auto emit = [&](const dds::PendingTelemetry& p, const dds::PlantTruth* truth) {
    if (o.count == 0 || csv.rows() < o.count) csv.row(p, truth);
  };
  int rc = 0;
  const char* why = "interrupted";
  for (;;) {
    if (stop.requested()) break;
    sub.poll(kPollTimeout, sink);
    const std::int64_t now = rt::monotonic_now_ns();
    sink.joiner.drain(now, emit);
    if (now - last_flush_ns >= kFlushPeriod_ns) {
      csv.flush();
      esc_csv.flush();
      last_flush_ns = now;
    }
    if (sink.telemetry_received == 0) {
      if (timeout_ns > 0 && now - start_ns >= timeout_ns) {
        std::fprintf(
            stderr, "%s\n",
            no_data_message(config.topic_name<dds::Telemetry>(), o.common.timeout_s, config)
                .c_str());
        rc = 1;
        why = "no telemetry";
        break;
      }
      continue;
    }
    // Duration and count are measured from the first telemetry sample.
    if (duration_ns > 0 && sink.last_rx_ns - sink.first_rx_ns >= duration_ns) {
      why = "duration reached";
      break;
    }
    if (o.count > 0 && sink.telemetry_received >= o.count) {
      why = "count reached";
      break;
    }
    if (idle_ns > 0 && now - sink.last_rx_ns >= idle_ns) {
      why = "telemetry stopped";
      break;
    }
  }
  sink.joiner.flush(emit);
  csv.flush();
  esc_csv.flush();
  std::uint64_t lost = 0, gaps = 0;
  for (const auto& [vehicle, s] : sink.seq) {
    lost += s.lost();
    gaps += s.gaps();
  }
  std::fprintf(stderr,
               "hil-telemetry record: %s: %llu rows (%llu joined with plant truth), %llu samples "
               "lost in %llu gaps -> %s; %llu EscStatus rows%s%s\n",
               why, static_cast<unsigned long long>(csv.rows()),
               static_cast<unsigned long long>(sink.joiner.joined()),
               static_cast<unsigned long long>(lost), static_cast<unsigned long long>(gaps),
               o.file.c_str(), static_cast<unsigned long long>(esc_csv.rows()),
               esc_csv.rows() > 0 ? " -> " : "", esc_csv.rows() > 0 ? esc_csv.path().c_str() : "");
  return rc;
}

}  // namespace adrc::tools
