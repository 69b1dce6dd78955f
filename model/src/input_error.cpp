#include "holdfast/model/input_error.hpp"

namespace holdfast {
namespace {

std::string compose(const std::string& file, const std::string& key, const std::string& message,
                    int line) {
  std::string text;
  if (!file.empty()) {
    text += file;
    if (line > 0) text += ":" + std::to_string(line);
    text += ": ";
  }
  if (!key.empty()) text += key + ": ";
  return text + message;
}

}  // namespace

InputError::InputError(std::string file, std::string key, std::string message, int line)
    : std::runtime_error(compose(file, key, message, line)),
      file_(std::move(file)),
      key_(std::move(key)),
      line_(line) {}

}  // namespace holdfast
