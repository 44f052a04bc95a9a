#include "apps/hil-can/decode_command.hpp"

#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>

#include "apps/hil-can/message_json.hpp"
#include "can/candump_parse.hpp"
#include "can/dronecan/messages.hpp"
#include "common/errno_text.hpp"

namespace adrc::hil_can {
namespace {

namespace dc = can::dronecan;
namespace bench = can::bench;

constexpr std::uint64_t kMaxMalformedWarnings = 10;

dc::ReassemblerConfig reassembler_config(const DecodeOptions& o) {
  return dc::ReassemblerConfig{dc::accept_bench_messages, o.timeout_ms * 1000, 0};
}

std::string timestamp_text(std::uint64_t us) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "(%" PRIu64 ".%06" PRIu64 ")", us / 1'000'000, us % 1'000'000);
  return buf;
}

}  // namespace

LogDecoder::LogDecoder(const DecodeOptions& options)
    : options_(options), rx_(reassembler_config(options)) {}

std::uint64_t LogDecoder::rejected() const noexcept {
  const dc::RxCounters& c = rx_.counters();
  const std::uint64_t dronecan = c.rejected_frames() - c.not_extended - c.unaccepted_type;
  const bench::BenchCounters& b = bench_.counters();
  return dronecan + b.rejected() - b.unknown_id + c.incomplete + c.timeout;
}

void LogDecoder::feed(std::string_view line, std::ostream& out, std::ostream& err) {
  ++stats_.lines;
  can::LoggedFrame lf;
  const can::LineStatus status = can::parse_candump_line(line, lf);
  if (status == can::LineStatus::empty) return;
  if (status == can::LineStatus::malformed) {
    ++stats_.malformed_lines;
    if (stats_.malformed_lines <= kMaxMalformedWarnings) {
      err << "hil-can decode: line " << stats_.lines << ": not a candump frame: '"
          << line.substr(0, 100) << (line.size() > 100 ? "...'" : "'") << "\n";
      if (stats_.malformed_lines == kMaxMalformedWarnings) {
        err << "hil-can decode: further malformed lines are only counted\n";
      }
    }
    return;
  }
  ++stats_.frames;
  if (lf.error_frame) {
    ++stats_.error_frames;
    return;
  }
  // Without timestamps (candump without -t) time stands still: no stale-transfer timeouts.
  if (lf.has_timestamp) last_timestamp_us_ = lf.timestamp_us;

  Json obj;
  if (lf.has_timestamp) obj["rx_timestamp_us"] = lf.timestamp_us;
  obj["iface"] = std::string(lf.iface_view());
  if (lf.frame.extended) {
    dc::RxTransfer tr;
    const dc::RxStatus rs = rx_.accept(lf.frame, last_timestamp_us_, tr);
    if (rs == dc::RxStatus::unaccepted_type) ++stats_.unknown_types;
    if (rs != dc::RxStatus::complete) return;
    dc::Message msg;
    if (dc::decode_transfer(tr, msg) != dc::DecodeStatus::ok) {
      ++stats_.undecodable;
      return;
    }
    obj["type"] = std::string(dc::message_name(tr.data_type_id));
    obj["source_node"] = tr.source_node;
    obj["priority"] = tr.priority;
    obj["transfer_id"] = tr.transfer_id;
    add_fields(obj, msg);
    ++stats_.transfers;
  } else {
    bench::Message msg;
    const bench::BenchStatus bs = bench_.decode(lf.frame, msg);
    if (bs == bench::BenchStatus::unknown_id) ++stats_.unknown_types;
    if (bs != bench::BenchStatus::ok) return;
    obj["type"] = "bench." + std::string(bench::frame_name(lf.frame.id));
    add_fields(obj, msg, lf.frame);
    ++stats_.bench_frames;
  }
  if (options_.json) {
    out << obj.dump() << '\n';
  } else {
    if (lf.has_timestamp) out << timestamp_text(lf.timestamp_us) << ' ';
    out << lf.iface_view() << ' ' << to_text(obj) << '\n';
  }
}

void LogDecoder::print_summary(std::ostream& err) const {
  err << "hil-can decode: " << stats_.lines << " lines, " << stats_.frames << " frames, "
      << stats_.transfers << " DroneCAN transfers, " << stats_.bench_frames << " bench frames, "
      << stats_.malformed_lines << " malformed lines, " << stats_.error_frames << " error frames, "
      << stats_.unknown_types << " frames of unknown types, " << rejected() << " rejected\n";
  const dc::RxCounters& c = rx_.counters();
  const std::pair<const char*, std::uint64_t> dronecan[] = {
      {"fd_frame", c.fd_frame},
      {"empty_frame", c.empty_frame},
      {"anonymous_multi_frame", c.anonymous_multi_frame},
      {"missed_start", c.missed_start},
      {"wrong_toggle", c.wrong_toggle},
      {"unexpected_transfer_id", c.unexpected_transfer_id},
      {"short_first_frame", c.short_first_frame},
      {"payload_overflow", c.payload_overflow},
      {"bad_crc", c.bad_crc},
      {"sessions_full", c.sessions_full},
      {"incomplete", c.incomplete},
      {"timeout", c.timeout},
      {"discarded", c.discarded},
  };
  for (const auto& [name, n] : dronecan) {
    if (n > 0) err << "  DroneCAN " << name << ": " << n << "\n";
  }
  const bench::BenchCounters& b = bench_.counters();
  const std::pair<const char*, std::uint64_t> benchc[] = {
      {"wrong_length", b.wrong_length},   {"wrong_format", b.wrong_format},
      {"reserved_bits", b.reserved_bits}, {"non_finite", b.non_finite},
      {"out_of_range", b.out_of_range},   {"invalid_quaternion", b.invalid_quaternion},
  };
  for (const auto& [name, n] : benchc) {
    if (n > 0) err << "  bench " << name << ": " << n << "\n";
  }
  if (stats_.undecodable > 0)
    err << "  DroneCAN wrong payload length: " << stats_.undecodable << "\n";
}

int run_decode(const DecodeOptions& options, std::istream& stdin_stream, std::ostream& out,
               std::ostream& err) {
  std::ifstream file;
  std::istream* in = &stdin_stream;
  if (options.input != "-") {
    file.open(options.input);
    if (!file) {
      err << "hil-can decode: cannot open '" << options.input << "': " << errno_text(errno)
          << "\n";
      return 1;
    }
    in = &file;
  }
  LogDecoder decoder(options);
  std::string line;
  while (std::getline(*in, line)) decoder.feed(line, out, err);
  out.flush();
  if (!options.quiet) decoder.print_summary(err);
  const bool bad = decoder.stats().malformed_lines > 0 || decoder.rejected() > 0 ||
                   decoder.stats().undecodable > 0;
  return options.strict && bad ? 1 : 0;
}

void add_decode_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<DecodeOptions>();
  CLI::App* sub = app.add_subcommand(
      "decode",
      "Decode candump text (candump -L / -l log format, or candump's default format) and print "
      "each completed DroneCAN transfer and bench frame");
  sub->add_option("file", options->input, "candump output to read; '-' for stdin")
      ->capture_default_str();
  sub->add_flag("--json", options->json,
                "one JSON object per line: type, source_node, priority, transfer_id (DroneCAN), "
                "rx_timestamp_us, iface, and the fields under their DSDL / DBC names");
  sub->add_flag("--strict", options->strict,
                "exit with status 1 if a line was malformed or a frame rejected");
  sub->add_flag("-q,--quiet", options->quiet, "no summary on stderr");
  sub->add_option("--timeout-ms", options->timeout_ms, "DroneCAN stale-transfer timeout (log time)")
      ->capture_default_str()
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{60000}));
  sub->callback(
      [options, &exit_code] { exit_code = run_decode(*options, std::cin, std::cout, std::cerr); });
}

}  // namespace adrc::hil_can
