#pragma once
// Reading scene files (YAML; the format is docs/scene-format.md).

#include <filesystem>
#include <string>

#include "holdfast/model/scene.hpp"

namespace holdfast {

/// Reads and validates the scene file at `path`. Relative paths inside it (robot.urdf) are
/// resolved against the file's folder. Throws holdfast::InputError naming the file, the dotted
/// key (e.g. "task.operations[3].wrench_tool.force_N[2]"), the 1-based line, the value seen
/// and what was expected, for: unreadable files, YAML syntax errors, unknown or duplicate keys,
/// missing keys, wrong types, NaN/inf numbers, negative masses or friction, sizes <= 0, unknown
/// operation kinds or faces, points off their face, and a URDF path that does not exist.
Scene load_scene(const std::filesystem::path& path);

/// As load_scene, from YAML text already in memory. `file_name_for_messages` is used in error
/// messages and stored as Scene::source_file; `base_dir` resolves relative paths.
Scene parse_scene(const std::string& yaml, const std::string& file_name_for_messages,
                  const std::filesystem::path& base_dir);

}  // namespace holdfast
