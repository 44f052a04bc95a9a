// Command-line options shared by the bench tools (CLI11, header-only; not part of libdds).
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "dds/security.hpp"
#include "dds/topics.hpp"

namespace adrc::dds {

struct BusOptions {
  std::optional<int> domain_id;
  std::optional<std::string> topic_prefix;
  std::optional<std::string> security_dir;  // --dds-security DIR: DDS Security on
  std::optional<std::string> role;          // --dds-role ROLE (else default_role)
  std::string default_role = "observer";    // the program's own role (add_bus_options)

  // The credentials, if --dds-security was given (--dds-role alone is a usage error of CLI11).
  std::optional<Security> security() const {
    if (!security_dir) return std::nullopt;
    return Security{*security_dir, role.value_or(default_role)};
  }

  // Environment defaults (BusConfig::from_env), overridden by the options given. With DDS
  // Security, checks the credentials for `use` (dds/security.hpp: one line naming the file and
  // what is wrong). Throws std::invalid_argument (SecurityError is one) on a bad value.
  BusConfig resolve(const TopicUse& use = {}) const {
    BusConfig c = BusConfig::from_env();
    if (domain_id) c.domain_id = *domain_id;
    if (topic_prefix) c.topic_prefix = *topic_prefix;
    c.security = security();
    c.validate();
    if (c.security) check_security(*c.security, c.domain_id, c.topic_prefix, use);
    return c;
  }
};

// --domain, --topic-prefix, --dds-security, --dds-role. `default_role`: the role a program
// takes with --dds-security alone (hil-telemetry: observer, hil-reference: operator, ...).
inline void add_bus_options(CLI::App& app, BusOptions& options,
                            const std::string& default_role = "observer") {
  options.default_role = default_role;
  app.add_option("-d,--domain", options.domain_id, "DDS domain id (default: $ADRC_DDS_DOMAIN or 0)")
      ->check(CLI::Range(0, kMaxDomainId));
  app.add_option("--topic-prefix", options.topic_prefix,
                 "topic name prefix (default: $ADRC_DDS_TOPIC_PREFIX or 'adrc')");
  CLI::Option* dir = app.add_option("--dds-security", options.security_dir,
                                     "DDS Security on, with the credentials in DIR (made by "
                                     "scripts/dds-security init; default: off)")
                         ->type_name("DIR");
  app.add_option("--dds-role", options.role,
                 "with --dds-security: the role whose certificate and permissions to use, a "
                 "folder of DIR/roles (default: " +
                     default_role + ")")
      ->type_name("ROLE")
      ->needs(dir);
}

}  // namespace adrc::dds
