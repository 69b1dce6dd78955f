#pragma once
// A DDS domain participant (Cyclone DDS underneath; its headers stay in dds/src).
//
// Configuration, in order of precedence:
//   1. ParticipantSettings::config when not empty (Cyclone XML text and/or file:// URIs, the same
//      syntax as CYCLONEDDS_URI);
//   2. the shipped loopback-only configuration (dds/config/cyclone-loopback.xml, built into the
//      library) when ParticipantSettings::loopback_only is set;
//   3. otherwise Cyclone's standard CYCLONEDDS_URI environment variable (or Cyclone's defaults,
//      which pick the first non-loopback interface and use multicast).
// Within one process all participants of a domain id share that domain's configuration: the
// first participant created on it decides. Creating and destroying participants of the same
// domain id from several threads at once is not supported.

#include <cstdint>
#include <memory>
#include <string>

namespace holdfast::dds {

struct ParticipantSettings {
  std::uint32_t domain_id = 0;  // 0..230 (RTPS port mapping)
  bool loopback_only = false;   // use the shipped loopback-only configuration
  std::string config;           // explicit Cyclone configuration; overrides loopback_only
};

/// Where a participant's configuration came from.
enum class ConfigSource : std::uint8_t { kExplicit, kLoopback, kEnvironment };

/// The shipped loopback-only Cyclone configuration (the text of dds/config/cyclone-loopback.xml).
const std::string& loopback_config_xml();

/// Owns one Cyclone participant (and the domain, when it created it). Move-only. Creating one
/// with a configuration Cyclone rejects throws holdfast::InputError naming the source
/// ("CYCLONEDDS_URI", "ParticipantSettings.config") and the domain id.
class Participant {
 public:
  explicit Participant(const ParticipantSettings& settings = {});
  ~Participant();
  Participant(Participant&&) noexcept;
  Participant& operator=(Participant&&) noexcept;
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  std::uint32_t domain_id() const noexcept;
  ConfigSource config_source() const noexcept;

  struct Impl;  // defined in dds/src; used by Writer and Reader
  Impl& impl() const noexcept { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace holdfast::dds
