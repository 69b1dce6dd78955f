#pragma once
#include <string>

namespace holdfast {

/// holdfast's version, "MAJOR.MINOR.PATCH".
std::string version();

}  // namespace holdfast
