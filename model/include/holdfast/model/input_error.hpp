#pragma once
// The one exception type for bad input from a user: a file, key or value holdfast cannot use.
// Expected outcomes (unstable, IK failed, no path) are results, never exceptions.

#include <stdexcept>
#include <string>

namespace holdfast {

class InputError : public std::runtime_error {
 public:
  /// `file` the file read (may be empty for in-memory input), `key` the dotted path of the
  /// offending entry (e.g. "task.operations[3].force_N"), `line` 1-based or 0 when unknown,
  /// `message` what is wrong with the value and what was expected.
  /// what() reads "FILE:LINE: KEY: MESSAGE".
  InputError(std::string file, std::string key, std::string message, int line = 0);

  const std::string& file() const noexcept { return file_; }
  const std::string& key() const noexcept { return key_; }
  int line() const noexcept { return line_; }

 private:
  std::string file_;
  std::string key_;
  int line_ = 0;
};

}  // namespace holdfast
