// `holdfast plan --publish` (issue 7): see publish.hpp.

#include "holdfast/publish.hpp"

#include <chrono>
#include <cmath>
#include <ostream>

#include "holdfast/dds/participant.hpp"
#include "holdfast/dds/topics.hpp"
#include "holdfast/model/input_error.hpp"

namespace holdfast::app {

void add_publish_options(CLI::App& command, PublishOptions& options) {
  command.add_flag("--publish", options.enabled,
                   "Also publish the plan on DDS (topic holdfast_plan) and wait for subscribers");
  command.add_option("--publish-wait", options.wait_s,
                     "Longest wait (s) for subscribers to match and acknowledge")
      ->capture_default_str();
  command.add_option("--publish-subscribers", options.subscribers,
                     "Wait until this many subscribers matched before publishing (0: do not wait)")
      ->capture_default_str();
  command.add_option("--publish-id", options.request_id,
                     "Request id (DDS key) of the published plan (default: the scene name)");
  command.add_option("--dds-domain", options.domain, "DDS domain id (0..230)")
      ->capture_default_str();
  command.add_flag("--dds-loopback", options.loopback,
                   "Use the shipped loopback-only DDS configuration instead of CYCLONEDDS_URI");
}

int publish_plan(const Plan& plan, const PublishOptions& options, std::ostream& out) {
  using Clock = std::chrono::steady_clock;
  if (!std::isfinite(options.wait_s) || options.wait_s < 0.0) {
    throw InputError("(command line)", "--publish-wait",
                     std::to_string(options.wait_s) + " must be a finite number of seconds >= 0");
  }
  if (options.domain > 230) {
    throw InputError("(command line)", "--dds-domain",
                     std::to_string(options.domain) + " is not a domain id (0..230)");
  }
  dds::PlanMessage message;
  message.request_id = options.request_id.empty() ? plan.scene_name : options.request_id;
  if (message.request_id.empty()) message.request_id = "plan";
  if (message.request_id.size() > dds::kMaxRequestIdLength) {
    throw InputError("(command line)", "--publish-id",
                     "'" + message.request_id.substr(0, 80) + "' has " +
                         std::to_string(message.request_id.size()) + " characters, at most " +
                         std::to_string(dds::kMaxRequestIdLength) + " are allowed");
  }
  message.plan = plan;

  dds::ParticipantSettings settings;
  settings.domain_id = options.domain;
  settings.loopback_only = options.loopback;
  dds::Participant participant(settings);
  dds::Writer<dds::PlanMessage> writer(participant);

  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(options.wait_s));
  const auto left = [&] {
    return std::chrono::duration_cast<std::chrono::milliseconds>(
        std::max(Clock::duration::zero(), deadline - Clock::now()));
  };
  const auto start = Clock::now();
  const bool matched_enough =
      options.subscribers == 0 ||
      writer.wait_for_readers(options.subscribers, left()) == dds::WaitStatus::kOk;
  if (writer.write(message) != dds::WriteStatus::kOk) {
    out << "publish: writing plan '" << message.request_id << "' timed out\n";
    return 1;
  }
  const bool acked = writer.wait_for_acks(left()) == dds::WaitStatus::kOk;
  const dds::EndpointStatus status = writer.status();
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  out << "published plan '" << message.request_id << "' on domain " << options.domain << ": "
      << status.matched << " subscriber(s) matched, ";
  if (acked) {
    out << status.matched << " of " << status.matched << " acknowledged";
  } else {
    out << "not all acknowledged within " << options.wait_s << " s";
  }
  out << " (" << seconds << " s)";
  if (!matched_enough) out << "; fewer than the " << options.subscribers << " awaited";
  if (status.incompatible_qos > 0) out << "; " << status.incompatible_qos << " incompatible-QoS readers";
  out << "\n";
  return matched_enough && acked ? 0 : 1;
}

}  // namespace holdfast::app
