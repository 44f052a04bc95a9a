// hil-telemetry record FILE.csv: one row per Telemetry sample, joined with the PlantTruth
// sample nearest in stamp_ns (dds/truth_join.hpp). Columns: the Telemetry fields
// (dds/sample_fields.hpp), latency_us (DDS source timestamp to reception), truth_dt_us
// (truth stamp - telemetry stamp, empty when not joined), then truth_<PlantTruth fields>.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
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

struct RecordSink : SinkBase {
  using SinkBase::on;
  explicit RecordSink(const dds::JoinOptions& join) : joiner(join) {}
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
};

class CsvWriter {
 public:
  explicit CsvWriter(const std::string& path)
      : buffer_(1 << 20), file_(std::fopen(path.c_str(), "w")) {
    if (!file_) {
      throw std::runtime_error("cannot open '" + path + "' for writing: " + errno_text(errno));
    }
    // Written out when full and every second (flush()); glibc ignores the size without a buffer.
    std::setvbuf(file_.get(), buffer_.data(), _IOFBF, buffer_.size());
    line_ = dds::csv_header<dds::Telemetry>() + ",latency_us,truth_dt_us," +
            dds::csv_header<dds::PlantTruth>("truth_") + "\n";
    put();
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
    put();
    ++rows_;
  }
  void flush() {
    if (std::fflush(file_.get()) != 0)
      throw std::runtime_error("write failed: " + errno_text(errno));
  }
  std::uint64_t rows() const noexcept { return rows_; }

 private:
  void put() {
    if (std::fwrite(line_.data(), 1, line_.size(), file_.get()) != line_.size()) {
      throw std::runtime_error("write failed: " + errno_text(errno));
    }
  }
  std::vector<char> buffer_;  // outlives file_ (declared first, destroyed last)
  std::unique_ptr<std::FILE, FileCloser> file_;
  std::string line_;
  std::uint64_t rows_ = 0;
};

}  // namespace

int run_record(const RecordOptions& o, rt::StopSignals& stop) {
  const TopicSelection topics{.telemetry = true, .truth = true};
  const dds::BusConfig config = o.common.bus.resolve(topic_use(topics));
  dds::JoinOptions join;
  join.tolerance_ns = static_cast<std::int64_t>(o.join_tolerance_ms * 1e6);
  join.hold_ns = static_cast<std::int64_t>(o.hold_ms * 1e6);
  Subscription sub(config, topics, vehicle_filter(o.common));
  CsvWriter csv(o.file);
  RecordSink sink(join);
  std::fprintf(stderr, "hil-telemetry record: %s -> %s (%s)\n", sub.topic_list().c_str(),
               o.file.c_str(), dds::describe_bus(config).c_str());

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
  std::uint64_t lost = 0, gaps = 0;
  for (const auto& [vehicle, s] : sink.seq) {
    lost += s.lost();
    gaps += s.gaps();
  }
  std::fprintf(stderr,
               "hil-telemetry record: %s: %llu rows (%llu joined with plant truth), %llu samples "
               "lost in %llu gaps -> %s\n",
               why, static_cast<unsigned long long>(csv.rows()),
               static_cast<unsigned long long>(sink.joiner.joined()),
               static_cast<unsigned long long>(lost), static_cast<unsigned long long>(gaps),
               o.file.c_str());
  return rc;
}

}  // namespace adrc::tools
