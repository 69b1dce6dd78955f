#pragma once
// The bytes of a fuzz input as a DDS PlanRequest (issue 7/9), shared by fuzz_dds_request.cpp and
// its regression test (tests/dds/request_regression_test.cpp). Layout: byte 0 = strategy (any
// value, also invalid ones), byte 1 = flags (bit 0 verify, bit 1 seed given, bit 2 required
// margin given, bit 3 carry margin given, bit 4 max removed links given, bit 5 time budget
// given), then text fields separated by '\x1e': request_id, scene_name, scene_yaml, resolution,
// target_count, state_rate_hz, force_scale, seed, required_margin, carry_margin,
// max_removed_links, time_budget_s. Missing fields keep their defaults; numbers are parsed
// leniently (strtod/strtoull) so that NaN, inf, negative and huge values reach the validation.

#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "holdfast/dds/messages.hpp"

namespace holdfast::fuzz {

inline dds::PlanRequestMessage request_from_bytes(const std::uint8_t* data, std::size_t size) {
  dds::PlanRequestMessage r;
  if (size > 0) r.settings.strategy = static_cast<dds::Strategy>(data[0]);
  const std::uint8_t flags = size > 1 ? data[1] : 0;
  r.settings.verify = (flags & 1) != 0;
  std::vector<std::string> fields(1);
  for (std::size_t i = 2; i < size; ++i) {
    if (data[i] == 0x1e) {
      fields.emplace_back();
    } else {
      fields.back().push_back(static_cast<char>(data[i]));
    }
  }
  fields.resize(12);
  // An unsigned number, clamped to the 32 bits the message carries.
  const auto u32 = [](const std::string& text) {
    const unsigned long long n = std::strtoull(text.c_str(), nullptr, 10);
    return n > 0xffffffffULL ? 0xffffffffU : static_cast<std::uint32_t>(n);
  };
  r.request_id = fields[0];
  r.scene_name = fields[1];
  r.scene_yaml = fields[2];
  r.settings.resolution = fields[3];
  if (!fields[4].empty()) r.settings.target_count = u32(fields[4]);
  if (!fields[5].empty()) r.settings.state_rate_hz = std::strtod(fields[5].c_str(), nullptr);
  if (!fields[6].empty()) r.settings.force_scale = std::strtod(fields[6].c_str(), nullptr);
  if ((flags & 2) != 0) r.settings.seed = std::strtoull(fields[7].c_str(), nullptr, 10);
  if ((flags & 4) != 0) r.settings.required_margin = std::strtod(fields[8].c_str(), nullptr);
  if ((flags & 8) != 0) r.settings.carry_margin = std::strtod(fields[9].c_str(), nullptr);
  if ((flags & 16) != 0) r.settings.max_removed_links = u32(fields[10]);
  if ((flags & 32) != 0) r.settings.time_budget_s = std::strtod(fields[11].c_str(), nullptr);
  return r;
}

}  // namespace holdfast::fuzz
