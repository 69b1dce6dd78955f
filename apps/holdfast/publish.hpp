#pragma once
// `holdfast plan ... --publish`: publish the plan on the DDS topic holdfast_plan (issue 7;
// docs/dds.md) and wait, bounded, for subscribers to acknowledge it.
//
// Wiring into a command (apps/holdfast/plan.cpp):
//   auto publish = std::make_shared<PublishOptions>();
//   add_publish_options(*sub, *publish);            // when registering the subcommand
//   ...
//   if (publish->enabled) code = publish_plan(result.plan, *publish, std::cout);
//
// The plan is latched (reliable, transient-local) only while this process lives: publish_plan
// first waits (at most --publish-wait s in total) until --publish-subscribers readers have
// matched, writes the plan, then waits for every matched reader to acknowledge it.

#include <cstdint>
#include <iosfwd>
#include <string>

#include <CLI/CLI.hpp>

#include "holdfast/plan/plan.hpp"

namespace holdfast::app {

struct PublishOptions {
  bool enabled = false;              ///< --publish
  double wait_s = 10.0;              ///< --publish-wait: total bound on both waits
  std::uint32_t subscribers = 1;     ///< --publish-subscribers: readers to wait for (0: none)
  std::string request_id;            ///< --publish-id (default: the plan's scene name)
  std::uint32_t domain = 0;          ///< --dds-domain
  bool loopback = false;             ///< --dds-loopback: the shipped loopback-only configuration
};

/// Adds --publish, --publish-wait, --publish-subscribers, --publish-id, --dds-domain and
/// --dds-loopback to `command`, bound to `options` (which must outlive parsing).
void add_publish_options(CLI::App& command, PublishOptions& options);

/// Publishes `plan` and reports on `out` ("published plan 'ID' ...: N of N subscribers
/// acknowledged" or what timed out). Returns 0 when at least `subscribers` readers matched and
/// every matched reader acknowledged within wait_s, 1 otherwise. Throws holdfast::InputError for
/// bad options (wait_s not finite and >= 0, a request id over 64 characters, domain > 230, a
/// CYCLONEDDS_URI Cyclone rejects).
int publish_plan(const Plan& plan, const PublishOptions& options, std::ostream& out);

}  // namespace holdfast::app
