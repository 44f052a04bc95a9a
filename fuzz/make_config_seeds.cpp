// Writes the seed corpora of the configuration fuzz targets: the shipped scenario files (also
// with --set lines and a faults: section), the shipped fault plans (also in their JSON form),
// and AttitudeReference samples of every mode (dds/reference_builders), under default and
// custom limits. Usage: fuzz_make_config_seeds DIR SOURCE_DIR  (creates DIR/<target>/seed_<n>)
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "dds/reference_builders.hpp"
#include "sim/fault_plan_yaml.hpp"

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

namespace {

void write(const fs::path& dir, const std::vector<Bytes>& seeds) {
  fs::create_directories(dir);
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    std::ofstream f(dir / ("seed_" + std::to_string(i)), std::ios::binary);
    f.write(reinterpret_cast<const char*>(seeds[i].data()),
            static_cast<std::streamsize>(seeds[i].size()));
  }
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Bytes bytes(const std::string& s) {
  return {s.begin(), s.end()};
}

// Without its comment lines and blank lines: the fuzzer's time goes to what the reader reads.
std::string without_comments(const std::string& text) {
  std::istringstream in(text);
  std::string out;
  for (std::string line; std::getline(in, line);) {
    const std::size_t first = line.find_first_not_of(' ');
    if (first == std::string::npos || line[first] == '#') continue;
    out += line + "\n";
  }
  return out;
}

std::vector<fs::path> yaml_files(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".yaml") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

template <class T>
void append(Bytes& b, const T& v) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
  b.insert(b.end(), p, p + sizeof v);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s DIR SOURCE_DIR\n", argv[0]);
    return 2;
  }
  const fs::path root = argv[1];
  const fs::path src = argv[2];

  std::vector<Bytes> scenarios;
  for (const auto& p : yaml_files(src / "scenarios")) {
    scenarios.push_back(bytes(without_comments(read(p))));
  }
  const std::string paper = without_comments(read(src / "scenarios" / "paper.yaml"));
  scenarios.push_back(bytes("#set duration_s=0.5\n#set controller.eso={bandwidth_rad_s: [30, 30, "
                            "30]}\n#set disturbances[0].scale=2\n" + paper));
  std::string with_faults = paper + "\nfaults:\n";
  std::istringstream plan(without_comments(read(src / "scenarios" / "faults" / "every-fault.yaml")));
  for (std::string line; std::getline(plan, line);) with_faults += "  " + line + "\n";
  scenarios.push_back(bytes(with_faults));
  write(root / "scenario_loader", scenarios);

  std::vector<Bytes> plans;
  for (const auto& p : yaml_files(src / "scenarios" / "faults")) {
    const std::string text = read(p);
    plans.push_back(bytes(without_comments(text)));
    plans.push_back(bytes(adrc::sim::fault_plan_json(adrc::sim::parse_fault_plan(text, p)).dump()));
  }
  plans.push_back(bytes("rules:\n  - {direction: to_plant, stuck: {mode: repeat, period_s: 1e-3}}\n"
                        "  - {direction: both, reorder: {probability: 0.5, distance: 3}, duplicate: "
                        "{probability: 0.5, copies: 3, gap_s: 1e-4}}\n"
                        "  - {direction: to_controller, end_s: 0.01, babble: {id: 0x1FFFFFFF, "
                        "extended: true, fd: true, brs: true, len: 64, pattern: random, load: 0.5, "
                        "data_bitrate_bps: 5000000}}\n"));
  write(root / "fault_plan", plans);

  namespace dds = adrc::dds;
  const adrc_msg_AttitudeReference refs[] = {
      dds::make_hold_reference(1),
      dds::make_attitude_reference(1, {0.9238795, 0.3826834, 0.0, 0.0}),
      dds::make_paper_reference(1),
      dds::make_constant_rate_reference(1, {0.1, -0.2, 0.3}),
      dds::make_rate_profile_reference(1, {0.5, 0.5, 0.5}, {2, 3, 4}, {0, 1, 2}, {0.1, 0, -0.1}),
  };
  std::vector<Bytes> gate;
  for (std::size_t i = 0; i < std::size(refs); ++i) {
    Bytes b = {0};  // default limits
    append(b, refs[i]);
    append(b, refs[(i + 1) % std::size(refs)]);
    gate.push_back(b);
  }
  Bytes custom = {1};
  append(custom, std::uint16_t{1});
  for (double v : {1e-3, 1.0, 3.0, 20.0, 3.0, 50.0}) append(custom, v);
  append(custom, refs[1]);
  append(custom, refs[2]);
  gate.push_back(custom);
  write(root / "reference_gate", gate);
  return 0;
}
