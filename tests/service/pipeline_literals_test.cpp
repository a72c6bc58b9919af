// Stage names and campaign/run/stage states are spelled in one place each (issue 12): the stage
// names in service/pipeline/stage_kind.cpp, the states in store/states.hpp. This test reads the
// sources and fails on a new literal elsewhere, naming the file and line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>

namespace {
namespace fs = std::filesystem;

// Files that are the mapping itself, or where the same words mean something else.
const std::set<std::string> kAllowed{
    "store/states.hpp",                    // the state names and the SQL CHECK values' mapping
    "service/pipeline/stage_kind.cpp",     // the stage names
    "service/campaign/campaign_spec.cpp",  // the spec's plan.pb/sa/bb/verify sections (JSON keys)
    "service/cli/doe_command.cpp",         // `doe design pb|bb`, the CSV's status column
};
// Directories where the words are not campaign states: JSON keys of analyses ("effects"), and
// the executors' error text of a cancelled job (executors know no campaign or stage).
const std::set<std::string> kAllowedDirs{"service/json/", "service/exec/"};

const std::regex kLiteral(R"re("(pilot|pb|sa|bb|ds|effects|recal|confirm|verify(_[0-9]+)?|ds_aor)")re"
                          R"re(|"(queued|running|done|failed|cancelled|planned)")re");

TEST(PipelineLiterals, StageAndStateNamesLiveInTheRegistryAndTheStateMapping) {
  const fs::path root = SOILCAL_SOURCE_DIR;
  std::string offenders;
  int files = 0;
  for (const char* dir : {"service", "store"}) {
    for (const auto& e : fs::recursive_directory_iterator(root / dir)) {
      const std::string ext = e.path().extension().string();
      if (!e.is_regular_file() || (ext != ".cpp" && ext != ".hpp")) continue;
      const std::string rel = fs::relative(e.path(), root).generic_string();
      ++files;
      if (kAllowed.count(rel)) continue;
      if (std::any_of(kAllowedDirs.begin(), kAllowedDirs.end(),
                      [&](const std::string& d) { return rel.rfind(d, 0) == 0; }))
        continue;
      std::ifstream in(e.path());
      std::string line;
      for (int n = 1; std::getline(in, line); ++n) {
        const auto comment = line.find("//");
        const std::string code = comment == std::string::npos ? line : line.substr(0, comment);
        std::smatch m;
        if (std::regex_search(code, m, kLiteral)) offenders += rel + ":" + std::to_string(n) + ": " + m.str() + "\n";
      }
    }
  }
  EXPECT_GT(files, 40);  // the walk found the sources
  EXPECT_TRUE(offenders.empty()) << "stage or state literals outside stage_kind.cpp and store/states.hpp:\n"
                                 << offenders;
}

}  // namespace
