#pragma once
/// What `soilcal --version` prints: the project version and the git commit the binary was built
/// from (`git describe --always`, "-dirty" with uncommitted changes, "unknown" outside a git
/// checkout). Defined in a file generated at build time (service/build_info.cmake).

namespace soilcal::service {

extern const char* const kVersion;
extern const char* const kGitCommit;

}  // namespace soilcal::service
