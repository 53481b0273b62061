#include "version/build_info.h"

#include "absl/strings/str_cat.h"
#include "version/build_info_values.h"  // Generated at build time (CMakeLists.txt).

namespace parapath {

const BuildInfo& GetBuildInfo() {
  static constexpr BuildInfo kInfo = {PARAPATH_BUILD_VERSION, PARAPATH_BUILD_COMMIT,
                                      PARAPATH_BUILD_TYPE};
  return kInfo;
}

std::string VersionLine(absl::string_view program) {
  const BuildInfo& info = GetBuildInfo();
  return absl::StrCat(program, " ", info.version, " (commit ", info.commit, ", ",
                      info.build_type, " build)");
}

}  // namespace parapath
