// Every verb of the real binary answers --help / -h with its own usage on stdout (exit 0), the
// top level names its version and git commit, and a bad option still fails with exit 2 naming it.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <string>

namespace {

struct Outcome {
  int exit_code;
  std::string out, err;
};

std::string slurp(const std::filesystem::path& path) {
  std::string text;
  if (FILE* f = std::fopen(path.c_str(), "r")) {
    std::array<char, 4096> buf{};
    while (std::size_t n = std::fread(buf.data(), 1, buf.size(), f)) text.append(buf.data(), n);
    std::fclose(f);
  }
  return text;
}

Outcome run(const std::string& args) {
  const auto err = std::filesystem::temp_directory_path() / "soilcal_cli_help_stderr.txt";
  FILE* pipe = popen((std::string(SOILCAL_BINARY) + " " + args + " 2>" + err.string()).c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out, slurp(err)};
}

struct HelpCase {
  const char* args;
  const char* usage;  // the verb's own usage line
};

TEST(CliHelp, EveryVerbAnswersHelpWithItsOwnUsage) {
  const HelpCase cases[] = {
      {"--help", "usage: soilcal <command>"},
      {"help", "usage: soilcal <command>"},
      {"run --help", "usage: soilcal run aor|shear"},
      {"run aor --help", "usage: soilcal run aor|shear"},
      {"run shear -h", "usage: soilcal run aor|shear"},
      {"help run", "usage: soilcal run aor|shear"},
      {"run-point --help", "usage: soilcal run-point"},
      {"synth --help", "usage: soilcal synth"},
      {"serve --help", "usage: soilcal serve"},
      {"doe --help", "soilcal doe design"},
      {"doe design --help", "usage: soilcal doe design"},
      {"doe analyze -h", "usage: soilcal doe analyze"},
      {"doe path --help", "usage: soilcal doe path"},
      {"bench --help", "usage: soilcal bench"},
      {"bench settle --help", "usage: soilcal bench"},
      // help wins over a bad flag or value beside it, and nothing runs
      {"run aor --no-such-flag --preset huge --help", "usage: soilcal run aor|shear"},
  };
  for (const HelpCase& c : cases) {
    const Outcome o = run(c.args);
    EXPECT_EQ(o.exit_code, 0) << c.args << "\n" << o.err;
    EXPECT_NE(o.out.find(c.usage), std::string::npos) << c.args << " printed:\n" << o.out;
    EXPECT_EQ(o.err, "") << c.args;
  }
  // each verb's usage documents its own options
  EXPECT_NE(run("run --help").out.find("--vtk-every"), std::string::npos);
  EXPECT_NE(run("run --help").out.find("--threads"), std::string::npos);
  EXPECT_NE(run("synth --help").out.find("--hidden"), std::string::npos);
  EXPECT_NE(run("doe analyze --help").out.find("--reduce"), std::string::npos);
  EXPECT_NE(run("serve --help").out.find("--port"), std::string::npos);
}

TEST(CliHelp, VersionNamesTheCommitTheBinaryWasBuiltFrom) {
  const Outcome o = run("--version");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  std::smatch m;
  ASSERT_TRUE(
      std::regex_match(o.out, m, std::regex(R"(soilcal (\d+\.\d+\.\d+) \(git ([0-9a-f]{7,40}|unknown)(-dirty)?\)\n)")))
      << o.out;
  const std::string commit = m[2];
  if (!std::filesystem::exists(std::string(SOILCAL_SOURCE_DIR) + "/.git"))
    GTEST_SKIP() << "not a git checkout: " << commit;
  ASSERT_NE(commit, "unknown");
  // an object of the source repository, and a commit (not just a plausible hex string)
  const std::string check = "git -C " + std::string(SOILCAL_SOURCE_DIR) + " cat-file -t " + commit + " 2>/dev/null";
  FILE* pipe = popen(check.c_str(), "r");
  std::array<char, 64> buf{};
  const std::size_t n = fread(buf.data(), 1, buf.size(), pipe);
  pclose(pipe);
  EXPECT_EQ(std::string(buf.data(), n), "commit\n") << commit;
}

TEST(CliHelp, BadOptionsStillFailNamingThem) {
  const Outcome flag = run("run aor --no-such-flag");
  EXPECT_EQ(flag.exit_code, 2);
  EXPECT_NE(flag.err.find("unknown option --no-such-flag"), std::string::npos) << flag.err;
  EXPECT_EQ(flag.out, "");
  const Outcome synth = run("synth --speciments 3");
  EXPECT_EQ(synth.exit_code, 2);
  EXPECT_NE(synth.err.find("--speciments"), std::string::npos) << synth.err;
  const Outcome preset = run("synth --preset coarse");  // every rig preset is allowed, this one is none
  EXPECT_EQ(preset.exit_code, 2);
  EXPECT_NE(preset.err.find("--preset: 'coarse' is not one of quick, standard, paper"), std::string::npos)
      << preset.err;
  const Outcome command = run("frobnicate");
  EXPECT_EQ(command.exit_code, 2);
  EXPECT_NE(command.err.find("unknown command 'frobnicate'"), std::string::npos) << command.err;
  EXPECT_EQ(run("").exit_code, 2);                         // no command: the usage on stderr, an error
  EXPECT_EQ(run("run aor --vtk-every 0.1").exit_code, 2);  // --vtk-every without --vtk
}

}  // namespace
