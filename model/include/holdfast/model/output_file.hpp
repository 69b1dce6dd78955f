#pragma once
// Writing output files so that an interrupted or failing run never leaves a half-written file
// and never truncates the previous one: the text goes to a temporary file beside the target,
// is flushed, and is renamed over the target in one step.

#include <filesystem>
#include <string_view>

namespace holdfast {

/// Writes `contents` to `path` atomically (temporary file + rename in the same folder).
/// Throws InputError naming the path when the folder is missing or not writable; on any failure
/// the previous file at `path`, if any, is left as it was.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace holdfast
