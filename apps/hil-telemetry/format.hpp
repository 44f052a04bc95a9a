// One-line human-readable renderings of the bench's samples, for `hil-telemetry echo`.
#pragma once

#include <string>

#include "dds/topics.hpp"

namespace adrc::tools {

std::string format_sample(const dds::Telemetry& t);
std::string format_sample(const dds::PlantTruth& t);
std::string format_sample(const dds::BenchStatus& s);
std::string format_sample(const dds::AttitudeReference& r);
std::string format_sample(const dds::EscStatus& e);

}  // namespace adrc::tools
