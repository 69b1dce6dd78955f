#pragma once
// plan.json (docs/plan-format.md): writing and reading a Plan. The writer is deterministic
// (fixed key order, shortest round-trip number formatting): the same plan gives byte-identical
// text. The reader validates everything (schema version, types, sizes, finite numbers, indices,
// segments covering the operations in order) and throws InputError naming the file, the key
// path (e.g. "configurations[2].left[3]") and the value.

#include <filesystem>
#include <string>

#include "holdfast/plan/plan.hpp"

namespace holdfast {

/// The plan as plan.json text (ends with a newline).
[[nodiscard]] std::string plan_to_json(const Plan& plan);

/// Writes plan.json atomically (write_file_atomically: an existing file is never truncated by
/// a failing run). InputError when the folder does not exist or is not writable.
void write_plan_file(const Plan& plan, const std::filesystem::path& path);

/// Parses plan.json text; `file_name_for_messages` names it in errors.
[[nodiscard]] Plan parse_plan(const std::string& json_text,
                              const std::string& file_name_for_messages);

/// Reads and parses a plan file (InputError when it cannot be read or is malformed).
[[nodiscard]] Plan read_plan_file(const std::filesystem::path& path);

}  // namespace holdfast
