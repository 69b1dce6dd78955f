// Typed writers and readers over Cyclone's C API, and the per-topic QoS of issue 7
// (documented in docs/dds.md).

#include "holdfast/dds/topics.hpp"

#include <stdexcept>
#include <string>
#include <thread>

#include "conversion.hpp"
#include "participant_impl.hpp"

namespace holdfast::dds {
namespace {

using Clock = std::chrono::steady_clock;

[[noreturn]] void fail(const char* what, dds_return_t rc) {
  throw std::runtime_error(std::string("holdfast::dds: ") + what + ": " + dds_strretcode(rc));
}

dds_entity_t check(const char* what, dds_entity_t handle) {
  if (handle < 0) fail(what, handle);
  return handle;
}

dds_duration_t to_ns(std::chrono::nanoseconds d) {
  return d.count() < 0 ? 0 : static_cast<dds_duration_t>(d.count());
}

// The QoS object for one endpoint; freed by its owner with dds_delete_qos.
struct QosHandle {
  dds_qos_t* qos = dds_create_qos();
  ~QosHandle() { dds_delete_qos(qos); }
};

void apply(const TopicQos& q, bool writer, dds_qos_t* qos) {
  if (q.depth < 1 && q.history == History::kKeepLast) {
    throw std::invalid_argument("holdfast::dds: keep-last depth must be >= 1, got " +
                                std::to_string(q.depth));
  }
  dds_qset_reliability(qos, q.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       to_ns(q.max_blocking_time));
  dds_qset_history(qos, q.history == History::kKeepAll ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST,
                   q.depth);
  dds_qset_durability(qos, q.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL
                                             : DDS_DURABILITY_VOLATILE);
  if (writer && q.transient_local) {
    // What late joiners get comes from here (shared/notes/dds.md trap 3), per instance.
    dds_qset_durability_service(qos, 0, DDS_HISTORY_KEEP_LAST, q.durability_service_depth,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  }
}

template <class Status>
WaitStatus poll_until(std::chrono::milliseconds timeout, Status reached) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    if (reached()) return WaitStatus::kOk;
    if (Clock::now() >= deadline) return WaitStatus::kTimeout;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

}  // namespace

// ---- QoS per topic (docs/dds.md) ----

TopicQos plan_qos() {
  TopicQos q;
  q.reliable = true;
  q.transient_local = true;
  q.history = History::kKeepLast;
  q.depth = 1;                     // the current plan of each request id
  q.durability_service_depth = 1;  // ... and that is what a late joiner gets, for every id
  return q;
}

TopicQos plan_request_qos() {
  TopicQos q;
  q.reliable = true;
  q.transient_local = false;  // a request is an event: a restarted server must not replay it
  q.history = History::kKeepAll;
  return q;
}

TopicQos plan_status_qos() {
  TopicQos q;
  q.reliable = true;
  q.transient_local = true;  // a client that subscribes late still sees how its request ended
  q.history = History::kKeepLast;
  q.depth = 16;
  q.durability_service_depth = 1;
  return q;
}

TopicQos execution_state_qos(bool keep_all, std::int32_t depth) {
  TopicQos q;
  q.reliable = true;
  q.transient_local = false;
  q.history = keep_all ? History::kKeepAll : History::kKeepLast;
  q.depth = keep_all ? 1 : depth;
  return q;
}

// ---- Writer ----

template <class Message>
struct Writer<Message>::Impl {
  dds_entity_t topic = 0;
  dds_entity_t writer = 0;
  typename detail::Idl<Message>::Type sample{};
  detail::Scratch<Message> scratch;

  ~Impl() {
    if (writer > 0) dds_delete(writer);
    if (topic > 0) dds_delete(topic);
  }
};

// The topic of Message on a participant; writers and readers each own their topic handle.
template <class Message>
dds_entity_t create_topic(dds_entity_t participant) {
  return check("create topic", dds_create_topic(participant, detail::Idl<Message>::descriptor(),
                                                TopicTraits<Message>::kName, nullptr, nullptr));
}

template <class Message>
Writer<Message>::Writer(Participant& participant, const TopicQos& qos)
    : impl_(std::make_unique<Impl>()) {
  const dds_entity_t p = participant.impl().participant;
  impl_->topic = create_topic<Message>(p);
  QosHandle q;
  apply(qos, true, q.qos);
  impl_->writer = check("create writer", dds_create_writer(p, impl_->topic, q.qos, nullptr));
}

template <class Message>
Writer<Message>::~Writer() = default;
template <class Message>
Writer<Message>::Writer(Writer&&) noexcept = default;
template <class Message>
Writer<Message>& Writer<Message>::operator=(Writer&&) noexcept = default;

template <class Message>
WriteStatus Writer<Message>::write(const Message& message) {
  detail::to_idl(message, impl_->scratch, impl_->sample);
  const dds_return_t rc = dds_write(impl_->writer, &impl_->sample);
  if (rc == DDS_RETCODE_TIMEOUT) return WriteStatus::kTimeout;
  if (rc < 0) fail("write", rc);
  return WriteStatus::kOk;
}

template <class Message>
WaitStatus Writer<Message>::wait_for_readers(std::uint32_t count,
                                             std::chrono::milliseconds timeout) {
  return poll_until(timeout, [&] { return status().matched >= count; });
}

template <class Message>
WaitStatus Writer<Message>::wait_for_acks(std::chrono::milliseconds timeout) {
  const dds_return_t rc = dds_wait_for_acks(impl_->writer, to_ns(timeout));
  if (rc == DDS_RETCODE_TIMEOUT) return WaitStatus::kTimeout;
  if (rc < 0) fail("wait for acknowledgements", rc);
  return WaitStatus::kOk;
}

template <class Message>
EndpointStatus Writer<Message>::status() const {
  dds_publication_matched_status_t matched;
  dds_offered_incompatible_qos_status_t incompatible;
  dds_return_t rc = dds_get_publication_matched_status(impl_->writer, &matched);
  if (rc < 0) fail("publication matched status", rc);
  rc = dds_get_offered_incompatible_qos_status(impl_->writer, &incompatible);
  if (rc < 0) fail("offered incompatible QoS status", rc);
  return {matched.current_count, incompatible.total_count};
}

// ---- Reader ----

template <class Message>
struct Reader<Message>::Impl {
  dds_entity_t topic = 0;
  dds_entity_t reader = 0;
  dds_entity_t condition = 0;
  dds_entity_t waitset = 0;

  ~Impl() {
    if (waitset > 0) dds_delete(waitset);
    if (condition > 0) dds_delete(condition);
    if (reader > 0) dds_delete(reader);
    if (topic > 0) dds_delete(topic);
  }
};

template <class Message>
Reader<Message>::Reader(Participant& participant, const TopicQos& qos)
    : impl_(std::make_unique<Impl>()) {
  const dds_entity_t p = participant.impl().participant;
  impl_->topic = create_topic<Message>(p);
  QosHandle q;
  apply(qos, false, q.qos);
  impl_->reader = check("create reader", dds_create_reader(p, impl_->topic, q.qos, nullptr));
  impl_->condition =
      check("create read condition", dds_create_readcondition(impl_->reader, DDS_ANY_STATE));
  impl_->waitset = check("create waitset", dds_create_waitset(p));
  const dds_return_t rc = dds_waitset_attach(impl_->waitset, impl_->condition, 0);
  if (rc < 0) fail("attach read condition", rc);
}

template <class Message>
Reader<Message>::~Reader() = default;
template <class Message>
Reader<Message>::Reader(Reader&&) noexcept = default;
template <class Message>
Reader<Message>& Reader<Message>::operator=(Reader&&) noexcept = default;

template <class Message>
TakeStatus Reader<Message>::take(Message& out, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    void* samples[1] = {nullptr};  // null: Cyclone lends its own buffer
    dds_sample_info_t info;
    const dds_return_t n = dds_take(impl_->reader, samples, &info, 1, 1);
    if (n < 0) fail("take", n);
    if (n > 0) {
      const bool valid = info.valid_data;
      if (valid) {
        detail::from_idl(*static_cast<const typename detail::Idl<Message>::Type*>(samples[0]), out);
      }
      const dds_return_t rc = dds_return_loan(impl_->reader, samples, n);
      if (rc < 0) fail("return loan", rc);
      if (valid) return TakeStatus::kSample;
      continue;  // a dispose or unregister notification: no data
    }
    const auto remaining = deadline - Clock::now();
    if (remaining <= Clock::duration::zero()) return TakeStatus::kTimeout;
    const dds_return_t rc = dds_waitset_wait(impl_->waitset, nullptr, 0, to_ns(remaining));
    if (rc < 0) fail("wait for data", rc);
  }
}

template <class Message>
WaitStatus Reader<Message>::wait_for_writers(std::uint32_t count,
                                             std::chrono::milliseconds timeout) {
  return poll_until(timeout, [&] { return status().matched >= count; });
}

template <class Message>
EndpointStatus Reader<Message>::status() const {
  dds_subscription_matched_status_t matched;
  dds_requested_incompatible_qos_status_t incompatible;
  dds_return_t rc = dds_get_subscription_matched_status(impl_->reader, &matched);
  if (rc < 0) fail("subscription matched status", rc);
  rc = dds_get_requested_incompatible_qos_status(impl_->reader, &incompatible);
  if (rc < 0) fail("requested incompatible QoS status", rc);
  return {matched.current_count, incompatible.total_count};
}

template class Writer<PlanMessage>;
template class Writer<ExecutionStateMessage>;
template class Writer<PlanRequestMessage>;
template class Writer<PlanStatusMessage>;
template class Reader<PlanMessage>;
template class Reader<ExecutionStateMessage>;
template class Reader<PlanRequestMessage>;
template class Reader<PlanStatusMessage>;

}  // namespace holdfast::dds
