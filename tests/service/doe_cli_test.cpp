// The `soilcal doe` command line: the real binary for exit codes and messages, in-process for
// the JSON contract.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "service/cli/doe_command.hpp"

namespace soilcal::service {
namespace {

struct CommandResult {
  int exit_code;
  std::string output;  // stdout and stderr
};

CommandResult run_binary(const std::string& args) {
  const std::string cmd = std::string(SOILCAL_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

std::string example(const std::string& name) {
  return std::string(SOILCAL_SOURCE_DIR) + "/docs/examples/" + name;
}

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("soilcal_cli_" + name);
  std::ofstream(path) << text;
  return path.string();
}

nlohmann::json run_json(const std::vector<std::string>& args) {
  std::ostringstream out;
  EXPECT_EQ(run_doe_command(args, out), 0);
  return nlohmann::json::parse(out.str());
}

TEST(DoeCli, DesignPrintsCsvAndJson) {
  const CommandResult csv = run_binary("doe design bb --factors D:0.45:0.75,E:0.15:0.25,I:0.325:0.725 --center 5 --seed 1");
  ASSERT_EQ(csv.exit_code, 0) << csv.output;
  EXPECT_EQ(std::count(csv.output.begin(), csv.output.end(), '\n'), 18);  // header + 17 runs
  EXPECT_NE(csv.output.find("std_order,run_order,point_type,D,E,I,D_natural"), std::string::npos);
  const auto j = run_json({"design", "pb", "--factors", "A:0.3:0.5,B:1e6:5e6", "--runs", "8", "--json"});
  EXPECT_EQ(j["kind"], "plackett_burman");
  EXPECT_EQ(j["runs"].size(), 8u);
  EXPECT_EQ(j["factors"].size(), 7u);  // 2 factors + 5 dummy columns
  EXPECT_DOUBLE_EQ(j["runs"][7]["natural"]["B"].get<double>(), 1e6);
}

TEST(DoeCli, AnalyzeJsonCarriesTheDocumentedFields) {
  const auto j = run_json({"analyze", example("paper_bb_runs.csv"), "--model", "quadratic", "--response", "aor_deg",
                           "--diagnose", "--target", "44.32", "--levels", "D:0.45:0.75,E:0.15:0.25,I:0.325:0.725", "--json"});
  ASSERT_EQ(j["terms"].size(), 9u);
  for (const auto& t : j["terms"])
    for (const char* key : {"name", "coef", "se", "ss", "df", "F", "p"}) EXPECT_TRUE(t.contains(key)) << key;
  for (const char* row : {"model", "residual", "lack_of_fit", "pure_error", "total"})
    for (const char* key : {"df", "ss", "ms"}) EXPECT_TRUE(j[row].contains(key)) << row << "." << key;
  EXPECT_NEAR(j["model"]["p"].get<double>(), 0.0002, 0.00005);
  EXPECT_NEAR(j["lack_of_fit"]["p"].get<double>(), 0.4472, 0.00005);
  for (const char* key : {"r2", "adj_r2", "pred_r2", "press", "cv_percent", "adeq_precision"})
    EXPECT_TRUE(j[key].is_number()) << key;
  EXPECT_NEAR(j["r2"].get<double>(), 0.9661, 0.00005);
  const auto& d = j["diagnosis"];
  for (const char* key : {"added_terms", "rmse_before", "rmse_after", "lof_p_before", "lof_p_after"})
    EXPECT_TRUE(d.contains(key)) << key;
  EXPECT_TRUE(d["added_terms"].empty());  // the paper's quadratic lacks no term
  ASSERT_GE(j["solutions"].size(), 3u);
  const auto& s = j["solutions"][0];
  EXPECT_NEAR(s["predicted"].get<double>(), 44.32, 1e-5);
  EXPECT_LT(s["pi_low"].get<double>(), 44.32);
  EXPECT_GT(s["pi_high"].get<double>(), 44.32);
  EXPECT_TRUE(s["x"].contains("D") && s["x"].contains("E") && s["x"].contains("I"));
  EXPECT_GE(s["x_natural"]["D"].get<double>(), 0.45);
  EXPECT_LE(s["x_natural"]["D"].get<double>(), 0.75);
}

TEST(DoeCli, AnalyzeReadableTableAndReduction) {
  const CommandResult r = run_binary("doe analyze " + example("paper_bb_runs.csv") + " --response aor_deg --reduce 0.1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("Removed by backward elimination: E^2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Lack of Fit"), std::string::npos);
  EXPECT_NE(r.output.find("Adeq Precision"), std::string::npos);
}

TEST(DoeCli, DiagnoseNamesAHeldOutColumn) {
  // A 2^3 factorial plus centres where the response also depends on an undeclared column H.
  std::string csv = "A,B,H,y\n";
  const int h[] = {1, -1, -1, 1, -1, 1, 1, -1};
  for (int i = 0; i < 8; ++i) {
    const int a = i & 1 ? 1 : -1, b = i & 2 ? 1 : -1;
    for (int rep = 0; rep < 2; ++rep)
      csv += std::to_string(a) + "," + std::to_string(b) + "," + std::to_string(h[i]) + "," +
             std::to_string(10 + 2 * a - b + 1.5 * h[i] + 0.05 * (rep ? 1 : -1) * (i % 3 - 1)) + "\n";
  }
  const auto path = write_temp("heldout.csv", csv);
  const auto j = run_json({"analyze", path, "--model", "A+B", "--diagnose", "--json"});
  ASSERT_FALSE(j["diagnosis"]["added_terms"].empty());
  EXPECT_EQ(j["diagnosis"]["added_terms"][0], "H");
  EXPECT_LT(j["diagnosis"]["rmse_after"].get<double>(), 0.2 * j["diagnosis"]["rmse_before"].get<double>());
}

TEST(DoeCli, BadInputExitsNonZeroNamingTheProblem) {
  const auto missing = run_binary("doe analyze " + example("paper_bb_runs.csv") + " --response nope");
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.output.find("missing column 'nope'"), std::string::npos) << missing.output;

  const auto bad_cell = write_temp("badcell.csv", "A,B,y\n1,1,3\n-1,oops,2\n1,-1,4\n-1,-1,1\n");
  const auto cell = run_binary("doe analyze " + bad_cell + " --model linear");
  EXPECT_NE(cell.exit_code, 0);
  EXPECT_NE(cell.output.find("row 2, column 'B': 'oops' is not a finite number"), std::string::npos) << cell.output;

  const auto few = write_temp("few.csv", "A,B,y\n1,1,3\n-1,1,2\n1,-1,4\n-1,-1,1\n");
  const auto small = run_binary("doe analyze " + few + " --model quadratic");
  EXPECT_NE(small.exit_code, 0);
  EXPECT_NE(small.output.find("4 runs are too few"), std::string::npos) << small.output;

  const auto flag = run_binary("doe design bb --factors D:0.45:0.75,E:0.15:0.25,I:0.3:0.7 --centre 3");
  EXPECT_NE(flag.exit_code, 0);
  EXPECT_NE(flag.output.find("unknown option --centre"), std::string::npos) << flag.output;

  const auto runs = run_binary("doe design pb --factors A:0:1 --runs 10");
  EXPECT_NE(runs.exit_code, 0);
  EXPECT_NE(runs.output.find("8, 12, 16, 20, 24"), std::string::npos) << runs.output;

  EXPECT_NE(run_binary("doe analyze /nonexistent.csv").exit_code, 0);
}

}  // namespace
}  // namespace soilcal::service
