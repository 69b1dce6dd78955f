// Participant: one Cyclone domain participant, configured from an explicit string, the shipped
// loopback-only configuration, or CYCLONEDDS_URI (see participant.hpp).

#include "participant_impl.hpp"

#include <cstdlib>
#include <string>

#include "holdfast/model/input_error.hpp"

namespace holdfast::dds {
namespace {

// RTPS port mapping: 7400 + 250 * domain must stay below 65536 with room for participants.
constexpr std::uint32_t kMaxDomainId = 230;

const char* source_name(ConfigSource source) {
  switch (source) {
    case ConfigSource::kExplicit: return "ParticipantSettings.config";
    case ConfigSource::kLoopback: return "loopback configuration (dds/config/cyclone-loopback.xml)";
    case ConfigSource::kEnvironment: return "CYCLONEDDS_URI";
  }
  return "?";
}

}  // namespace

Participant::Participant(const ParticipantSettings& settings) : impl_(std::make_unique<Impl>()) {
  if (settings.domain_id > kMaxDomainId) {
    throw InputError("", "domain_id",
                     std::to_string(settings.domain_id) + " is out of range, expected 0.." +
                         std::to_string(kMaxDomainId));
  }
  impl_->domain_id = settings.domain_id;
  const std::string* config = nullptr;
  if (!settings.config.empty()) {
    impl_->source = ConfigSource::kExplicit;
    config = &settings.config;
  } else if (settings.loopback_only) {
    impl_->source = ConfigSource::kLoopback;
    config = &loopback_config_xml();
  }
  const std::string key = "domain " + std::to_string(settings.domain_id);

  dds_entity_t created_domain = 0;
  if (config != nullptr) {
    const dds_entity_t domain = dds_create_domain(settings.domain_id, config->c_str());
    if (domain > 0) {
      created_domain = domain;
    } else if (domain != DDS_RETCODE_PRECONDITION_NOT_MET) {
      // PRECONDITION_NOT_MET: this process already has the domain; share it (participant.hpp).
      throw InputError(source_name(impl_->source), key,
                       std::string("Cyclone DDS rejected the configuration: ") +
                           dds_strretcode(domain));
    }
  }

  impl_->participant = dds_create_participant(settings.domain_id, nullptr, nullptr);
  if (impl_->participant < 0) {
    const dds_return_t rc = impl_->participant;
    if (created_domain > 0) dds_delete(created_domain);
    std::string message = std::string("Cyclone DDS could not create a participant: ") +
                          dds_strretcode(rc);
    if (impl_->source == ConfigSource::kEnvironment) {
      const char* uri = std::getenv("CYCLONEDDS_URI");
      message += std::string(" (CYCLONEDDS_URI='") + (uri != nullptr ? uri : "") + "')";
    }
    throw InputError(source_name(impl_->source), key, message);
  }
}

Participant::~Participant() {
  if (!impl_ || impl_->participant <= 0) return;
  const dds_entity_t domain = dds_get_parent(impl_->participant);
  dds_delete(impl_->participant);
  // A domain created with dds_create_domain() outlives its participants; delete it with the
  // last of them. (Domains Cyclone created implicitly from CYCLONEDDS_URI go by themselves.)
  if (impl_->source != ConfigSource::kEnvironment && domain > 0 &&
      dds_get_children(domain, nullptr, 0) == 0) {
    dds_delete(domain);
  }
}

Participant::Participant(Participant&&) noexcept = default;
Participant& Participant::operator=(Participant&& other) noexcept {
  if (this != &other) {
    Participant dying(std::move(*this));
    impl_ = std::move(other.impl_);
  }
  return *this;
}

std::uint32_t Participant::domain_id() const noexcept { return impl_->domain_id; }
ConfigSource Participant::config_source() const noexcept { return impl_->source; }

}  // namespace holdfast::dds
