#include "holdfast/model/output_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include <sys/stat.h>
#include <unistd.h>

#include "holdfast/model/input_error.hpp"

namespace holdfast {

void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  const std::filesystem::path folder =
      path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::string temp = (folder / ("." + path.filename().string() + ".XXXXXX")).string();
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) {
    throw InputError(path.string(), "", std::string("cannot write here: ") + std::strerror(errno));
  }
  ::fchmod(fd, 0644);  // mkstemp makes it private; outputs are ordinary files
  std::FILE* file = ::fdopen(fd, "wb");
  bool ok = file != nullptr;
  if (ok) ok = std::fwrite(contents.data(), 1, contents.size(), file) == contents.size();
  if (ok) ok = std::fflush(file) == 0 && ::fsync(fd) == 0;
  const int saved_errno = errno;
  if (file != nullptr) std::fclose(file); else ::close(fd);
  if (ok && std::rename(temp.c_str(), path.c_str()) == 0) return;
  const int error = ok ? errno : saved_errno;
  std::remove(temp.c_str());
  throw InputError(path.string(), "", std::string("cannot write the file: ") + std::strerror(error));
}

}  // namespace holdfast
