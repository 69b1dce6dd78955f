// Built instead of the generated viewer_template.cpp when HOLDFAST_BUILD_VIEWER is OFF.

#include <string_view>

namespace holdfast::detail {
bool viewer_available() { return false; }
std::string_view viewer_template() { return {}; }
}  // namespace holdfast::detail
