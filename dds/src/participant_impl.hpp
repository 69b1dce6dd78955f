#pragma once
// Private to dds/: what a Participant holds, shared by participant.cpp and topics.cpp.

#include <dds/dds.h>

#include "holdfast/dds/participant.hpp"

namespace holdfast::dds {

struct Participant::Impl {
  dds_entity_t participant = 0;
  std::uint32_t domain_id = 0;
  ConfigSource source = ConfigSource::kEnvironment;
};

}  // namespace holdfast::dds
