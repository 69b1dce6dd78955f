#pragma once
// Typed writers and readers for holdfast's four topics, with the QoS documented in docs/dds.md:
//
//   topic                        type                      default QoS
//   holdfast_plan                holdfast::Plan            reliable, transient-local, keep-last 1
//                                                          per request id, durability-service
//                                                          keep-last 1 per request id
//   holdfast_execution_state     holdfast::ExecutionState  reliable, volatile, keep-all (complete
//                                                          stream; write() blocks <= 1 s)
//   holdfast_plan_request        holdfast::PlanRequest     reliable, volatile, keep-all
//   holdfast_plan_status         holdfast::PlanStatus      reliable, transient-local, keep-last 16
//                                                          per request id, late joiners get the
//                                                          latest status of each request
//
// Every topic is keyed by request_id (at most kMaxRequestIdLength characters). Writers and
// readers are not thread-safe: use one per thread. Expected outcomes (timeouts, nothing to
// take) are status values; an over-long request id throws holdfast::InputError; a failure inside
// Cyclone throws std::runtime_error with Cyclone's return-code text.

#include <chrono>
#include <cstdint>
#include <memory>

#include "holdfast/dds/messages.hpp"
#include "holdfast/dds/participant.hpp"

namespace holdfast::dds {

enum class History : std::uint8_t { kKeepLast, kKeepAll };

/// The QoS of one writer or reader. Readers use reliable/transient_local/history/depth; the
/// durability-service depth and the blocking time matter only to writers.
struct TopicQos {
  bool reliable = true;
  bool transient_local = false;
  History history = History::kKeepLast;
  std::int32_t depth = 1;  // keep-last depth per instance (request id)
  /// How many samples per instance a transient-local writer keeps for late joiners (Cyclone
  /// takes this from the durability-service policy, not from the writer history:
  /// shared/notes/dds.md trap 3).
  std::int32_t durability_service_depth = 1;
  /// How long a reliable write() may block when the writer's history is full (keep-all).
  std::chrono::milliseconds max_blocking_time{1000};
};

/// Defaults per topic (see the table above and docs/dds.md).
TopicQos plan_qos();
TopicQos plan_request_qos();
TopicQos plan_status_qos();
/// `keep_all` true: every sample reaches every matched reliable reader, in order, and the
/// writer is throttled by the slowest one. False: keep-last `depth`, a slow reader may miss
/// samples but never slows the writer down beyond the socket.
TopicQos execution_state_qos(bool keep_all = true, std::int32_t depth = 64);

/// Topic names and default QoS per message type.
template <class Message>
struct TopicTraits;
template <>
struct TopicTraits<PlanMessage> {
  static constexpr const char* kName = "holdfast_plan";
  static TopicQos qos() { return plan_qos(); }
};
template <>
struct TopicTraits<ExecutionStateMessage> {
  static constexpr const char* kName = "holdfast_execution_state";
  static TopicQos qos() { return execution_state_qos(); }
};
template <>
struct TopicTraits<PlanRequestMessage> {
  static constexpr const char* kName = "holdfast_plan_request";
  static TopicQos qos() { return plan_request_qos(); }
};
template <>
struct TopicTraits<PlanStatusMessage> {
  static constexpr const char* kName = "holdfast_plan_status";
  static TopicQos qos() { return plan_status_qos(); }
};

enum class [[nodiscard]] WaitStatus : std::uint8_t { kOk, kTimeout };
enum class [[nodiscard]] WriteStatus : std::uint8_t {
  kOk,
  kTimeout,  // a reliable keep-all writer stayed full for max_blocking_time: a reader is stuck
};
enum class [[nodiscard]] TakeStatus : std::uint8_t { kSample, kTimeout };

/// Match and QoS diagnostics (shared/notes/dds.md traps 6 and 7: when nothing matches, look at
/// incompatible_qos first).
struct EndpointStatus {
  std::uint32_t matched = 0;          // currently matched remote endpoints
  std::uint32_t incompatible_qos = 0; // total offered/requested-incompatible-QoS events
};

/// A writer of Message on its topic (TopicTraits<Message>::kName). Instantiated for the four
/// message types only.
template <class Message>
class Writer {
 public:
  explicit Writer(Participant& participant, const TopicQos& qos = TopicTraits<Message>::qos());
  ~Writer();
  Writer(Writer&&) noexcept;
  Writer& operator=(Writer&&) noexcept;
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Publishes one sample. holdfast's conversion does not allocate for ExecutionStateMessage
  /// (and for a Plan no larger than the ones written before); Cyclone's serializer allocates its
  /// own sample buffer.
  WriteStatus write(const Message& message);
  /// Waits until at least `count` readers are matched.
  WaitStatus wait_for_readers(std::uint32_t count, std::chrono::milliseconds timeout);
  /// Waits until every matched reliable reader has acknowledged everything written so far.
  WaitStatus wait_for_acks(std::chrono::milliseconds timeout);
  EndpointStatus status() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// A reader of Message on its topic. Instantiated for the four message types only.
template <class Message>
class Reader {
 public:
  explicit Reader(Participant& participant, const TopicQos& qos = TopicTraits<Message>::qos());
  ~Reader();
  Reader(Reader&&) noexcept;
  Reader& operator=(Reader&&) noexcept;
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// Takes the oldest unread sample into `out` (reusing its storage), waiting at most
  /// `timeout` for one to arrive. Dispose/unregister notifications are skipped.
  TakeStatus take(Message& out, std::chrono::milliseconds timeout);
  /// Waits until at least `count` writers are matched.
  WaitStatus wait_for_writers(std::uint32_t count, std::chrono::milliseconds timeout);
  EndpointStatus status() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace holdfast::dds
