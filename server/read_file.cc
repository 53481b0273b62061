#include "server/read_file.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace parapath {

absl::StatusOr<std::string> ReadFlagFile(absl::string_view flag,
                                         const std::string& path) {
  constexpr size_t kMaxBytes = size_t{1} << 20;
  if (path.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(flag, ": empty path"));
  }
  struct stat info {};
  if (stat(path.c_str(), &info) != 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(flag, " ", path, ": cannot read: ", std::strerror(errno)));
  }
  if (!S_ISREG(info.st_mode)) {
    return absl::InvalidArgumentError(
        absl::StrCat(flag, " ", path, ": cannot read: not a regular file"));
  }
  if (static_cast<size_t>(info.st_size) > kMaxBytes) {
    return absl::InvalidArgumentError(absl::StrCat(
        flag, " ", path, ": ", info.st_size, " bytes, over the limit of ", kMaxBytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return absl::InvalidArgumentError(
        absl::StrCat(flag, " ", path, ": cannot read: ", std::strerror(errno)));
  }
  std::string text((std::istreambuf_iterator<char>(in)),
                   std::istreambuf_iterator<char>());
  if (in.bad()) {
    return absl::InvalidArgumentError(absl::StrCat(flag, " ", path, ": read error"));
  }
  return text;
}

}  // namespace parapath
