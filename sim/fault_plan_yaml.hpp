// Fault plans (fault/plan.hpp) from YAML: a file of their own, the `faults:` section of a scenario
// file, or one rule given on a command line. docs/faults.md lists every key.
//
//   seed: 7
//   rules:
//     - name: lossy IMU
//       direction: to_controller            # to_plant | to_controller | both (default)
//       match: {id: 0x080, mask: 0x7F0}     # or {dronecan_type: 1030, source_node: 10}
//       start_s: 2.0
//       end_s: 4.0
//       drop: {probability: 0.02, burst: {p_enter: 0.01, p_exit: 0.25}}
//
// Read strictly, as scenarios are (sim/yaml_reader.hpp): unknown keys, wrong types and values out
// of range are refused with the file, the line, the YAML path and the allowed range:
//   faults.yaml:7: rules[0].drop.probability = 1.5 is not allowed (allowed: [0, 1])
// Integers (IDs, masks, counts) may be written in decimal or as 0x... hex. Not real-time: allocates
// and throws ScenarioError.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fault/plan.hpp"
#include "sim/yaml_reader.hpp"

namespace adrc::sim {

// The plan in the map `m` (a document, or a section whose path m.path() prefixes every message).
fault::FaultPlan read_fault_plan(MapReader m);

// One rule from `node`, read and validated under `path` ("rules[2]", or "" for a rule on its own).
fault::Rule read_fault_rule(YamlSource& source, const YAML::Node& node, const std::string& path);

// A plan from YAML text. `section`: the top-level key that holds it ("faults" in a scenario
// file), or "" when the document is the plan. `extra_rules`: rules as YAML text (e.g. the flow
// map "{direction: to_plant, drop: {probability: 0.1}}"), appended after the file's, each read as
// "<source_name> --rule <n>".
fault::FaultPlan parse_fault_plan(const std::string& yaml_text, const std::string& source_name,
                                  const std::string& section = "",
                                  const std::vector<std::string>& extra_rules = {});

// The same from a file (at most 1 MiB, a regular file).
fault::FaultPlan load_fault_plan(const std::string& path, const std::string& section = "",
                                 const std::vector<std::string>& extra_rules = {});

// The plan in the same schema, as JSON (which is YAML): what `hil-fault --check` prints and its
// summary records. parse_fault_plan() reads it back to the same plan.
nlohmann::ordered_json fault_plan_json(const fault::FaultPlan& plan);

}  // namespace adrc::sim
