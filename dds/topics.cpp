#include "dds/topics.hpp"

#include <charconv>
#include <cstdlib>
#include <stdexcept>

#include "common/config_error.hpp"

namespace adrc::dds {

namespace {

constexpr std::size_t kMaxPrefixLength = 64;

bool is_name_char(char c) noexcept {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

}  // namespace

int parse_domain_id(std::string_view text, std::string_view what) {
  int value = -1;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || value < 0 || value > kMaxDomainId) {
    throw ConfigError({std::string(what), "", -1, "'" + std::string(text) + "'",
                       "[0, " + value_text(std::int64_t{kMaxDomainId}) + "]", "",
                       "is not a domain id"});
  }
  return value;
}

BusConfig BusConfig::from_env() {
  BusConfig c;
  if (const char* d = std::getenv("ADRC_DDS_DOMAIN"); d != nullptr && *d != '\0') {
    c.domain_id = parse_domain_id(d, "ADRC_DDS_DOMAIN");
  }
  if (const char* p = std::getenv("ADRC_DDS_TOPIC_PREFIX"); p != nullptr && *p != '\0') {
    c.topic_prefix = p;
  }
  c.validate();
  return c;
}

void BusConfig::validate() const {
  require_range("BusConfig", "domain id", domain_id, 0, kMaxDomainId);
  const std::string& p = topic_prefix;
  bool ok = !p.empty() && p.size() <= kMaxPrefixLength && p.front() != '/' && p.back() != '/';
  for (std::size_t i = 0; ok && i < p.size(); ++i) {
    ok = is_name_char(p[i]) || (p[i] == '/' && p[i - 1] != '/');
  }
  if (!ok) {
    throw ConfigError({"BusConfig", "topic prefix", -1, "'" + p + "'",
                       "1.." + value_text(std::int64_t{kMaxPrefixLength}) +
                           " characters from [A-Za-z0-9_], parts separated by single '/'",
                       "", "is not valid"});
  }
}

std::string BusConfig::topic_name(std::string_view type_name) const {
  return topic_prefix + "/" + std::string(type_name);
}

std::string describe_bus(const BusConfig& config) {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  return "domain " + std::to_string(config.domain_id) + ", CYCLONEDDS_URI=" +
         (uri != nullptr && *uri != '\0' ? std::string(uri) : "unset (Cyclone defaults)") +
         (config.security ? ", DDS Security " + describe_security(*config.security) : "");
}

namespace {

Participant join(const BusConfig& config) {
  if (!config.security) return Participant(config.domain_id);
  const Qos qos = security_qos(*config.security);
  try {
    return Participant(config.domain_id, &qos);
  } catch (const DdsError& e) {
    throw DdsError(e.call() + " with DDS Security (" + describe_security(*config.security) +
                       "): Cyclone refused the credentials or could not load its security "
                       "plugins; its log says why",
                   e.code());
  }
}

}  // namespace

Bus::Bus(const BusConfig& config)
    : config_((config.validate(), config)),
      participant_(join(config)),
      telemetry_(participant_, config.topic_name<Telemetry>()),
      truth_(participant_, config.topic_name<PlantTruth>()),
      reference_(participant_, config.topic_name<AttitudeReference>()),
      status_(participant_, config.topic_name<BenchStatus>()) {}

}  // namespace adrc::dds
