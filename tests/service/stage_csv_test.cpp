// GET /api/campaigns/{id}/stages/{stage}.csv (issue 17): the real server and SQLite store, stages
// planned by the pipeline's own planners, responses synthesised from a known model plus noise,
// analysed by the pipeline; the CSV read back by `soilcal doe analyze` gives the stored ANOVA.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "service/cli/doe_command.hpp"
#include "service/http/campaign_api.hpp"
#include "service/http/http_server.hpp"
#include "service/json/analysis_json.hpp"
#include "service/pipeline/stage_csv.hpp"
#include "service/pipeline/stages.hpp"
#include "service_process.hpp"
#include "store/schema.hpp"

// After the project headers: <resolv.h> (through httplib) defines _res, a name Eigen uses.
#include <httplib.h>

namespace soilcal::service {
namespace {
using nlohmann::json;

std::string fresh_db() {
  const auto p =
      std::filesystem::temp_directory_path() / ("soilcal_stage_csv_" + std::to_string(::getpid()) + ".sqlite");
  for (const char* s : {"", "-wal", "-shm"}) std::filesystem::remove(p.string() + s);
  return p.string();
}

// The paper's nine factors, two replicates per PB point (so the main-effects fit has 14 residual
// df), one BB replicate.
const json kSpec = {{"name", "stage csv"}, {"preset", "quick"}, {"seed", 7}, {"plan", {{"pb", {{"replicates", 2}}}}}};

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) out.push_back(c);
  return out;
}

// Runs every queued run of a stage to `response(coded)` + N(0, sd^2); run `fail` fails instead.
void finish_runs(store::CampaignStore& store, std::int64_t stage_id, const std::function<double(const json&)>& response,
                 std::uint64_t seed, std::size_t fail, double sd = 0.4) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sd);
  const auto runs = store.runs_of_stage(stage_id);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    ASSERT_TRUE(store.start_run(runs[i].id));
    if (i == fail) ASSERT_EQ(store.fail_run(runs[i].id, "synthetic failure", 1, 0), "failed");
    else ASSERT_TRUE(store.finish_run(runs[i].id, response(json::parse(runs[i].coded_json)) + noise(rng), "{}", 1.0));
  }
}

class StageCsv : public ::testing::Test {
 protected:
  void SetUp() override {
    db_path_ = fresh_db();
    api_ = std::make_unique<CampaignApi>(
        db_path_, [] {}, 1);
    server_ = std::make_unique<HttpServer>(*api_, ServerOptions{"127.0.0.1", 0, std::nullopt, "", 64 * 1024});
    port_ = server_->bind();
    thread_ = std::thread([this] { server_->serve_bound(); });
    spec_ = std::get<CampaignSpec>(parse_campaign_spec(kSpec));
    db_ = std::make_unique<store::Database>(store::open_store(db_path_));
    store_ = std::make_unique<store::CampaignStore>(*db_);
    id_ = store_->create_campaign(spec_.name, to_json(spec_).dump());
    ASSERT_TRUE(store_->set_campaign_state(id_, "running", "pb"));
  }
  void TearDown() override {
    server_->stop();
    thread_.join();
  }
  httplib::Client client() const { return httplib::Client("127.0.0.1", port_); }
  std::string url(const std::string& tail) const { return "/api/campaigns/" + std::to_string(id_) + tail; }

  // A stage planned by `plan`, run on the synthetic model and analysed as the pipeline does.
  void run_stage(const StagePlan& plan, const std::function<double(const json&)>& model, std::size_t fail,
                 const std::function<StageAnalysis(const Runs&)>& analyze) {
    const std::string name = stage_name(plan.id);
    const auto stage_id = store_->create_stage(id_, name, plan.design.dump(), plan.points);
    ASSERT_TRUE(stage_id);
    finish_runs(*store_, *stage_id, model, name == "pb" ? 11 : 12, fail);
    const StageAnalysis a = analyze(store_->runs_of_stage(*stage_id));
    ASSERT_FALSE(a.failed) << a.message;
    store_->finish_stage(*stage_id, "done", a.analysis.dump());
  }

  // GET the stage's CSV, save it, and `soilcal doe analyze` it with the options the CSV documents.
  json analyze_csv(const std::string& stage) {
    auto c = client();
    auto r = c.Get(url("/stages/" + stage + ".csv"));
    EXPECT_TRUE(r);
    if (!r) return nullptr;
    EXPECT_EQ(r->status, 200) << r->body;
    EXPECT_EQ(r->get_header_value("Content-Type"), "text/csv; charset=utf-8");
    EXPECT_NE(r->get_header_value("Content-Disposition").find(stage + ".csv"), std::string::npos);
    const auto file = std::filesystem::temp_directory_path() /
                      ("soilcal_stage_csv_" + std::to_string(::getpid()) + "_" + stage + ".csv");
    std::ofstream(file) << r->body;
    csv_[stage] = r->body;
    std::vector<std::string> args{"analyze", file.string()};
    std::istringstream options(stage_csv_analyze_options(spec_, stage));
    for (std::string word; options >> word;) args.push_back(word);
    args.push_back("--json");
    std::ostringstream out;
    EXPECT_EQ(run_doe_command(args, out), 0);
    return json::parse(out.str());
  }

  json stored_analysis(const std::string& stage) {
    auto r = client().Get(url("/stages/" + stage));
    EXPECT_EQ(r->status, 200);
    return json::parse(r->body)["analysis"];
  }

  std::string db_path_;
  std::unique_ptr<CampaignApi> api_;
  std::unique_ptr<HttpServer> server_;
  int port_ = 0;
  std::thread thread_;
  CampaignSpec spec_;
  std::unique_ptr<store::Database> db_;
  std::unique_ptr<store::CampaignStore> store_;
  std::int64_t id_ = 0;
  std::map<std::string, std::string> csv_;
};

// Equal to 1e-9 relative (1e-12 absolute for values that are 0).
void expect_same(const json& got, const json& stored, const std::string& what) {
  ASSERT_TRUE(got.is_number() && stored.is_number()) << what << ": " << got << " vs " << stored;
  const double a = got.get<double>(), b = stored.get<double>();
  EXPECT_LE(std::abs(a - b), 1e-9 * std::max(std::abs(a), std::abs(b)) + 1e-12) << what << ": " << a << " vs " << b;
}

void expect_same_anova(const json& got, const json& stored) {
  ASSERT_TRUE(stored.contains("terms")) << stored.dump();
  ASSERT_EQ(got["terms"].size(), stored["terms"].size());
  for (std::size_t i = 0; i < stored["terms"].size(); ++i) {
    const json &g = got["terms"][i], &s = stored["terms"][i];
    EXPECT_EQ(g["name"], s["name"]);
    for (const char* k : {"coef", "se", "t", "ss", "F", "p"})
      expect_same(g[k], s[k], s["name"].get<std::string>() + "." + k);
  }
  expect_same(got["intercept"]["coef"], stored["intercept"]["coef"], "intercept");
  for (const char* row : {"model", "residual", "total"})
    for (const char* k : {"df", "ss"}) expect_same(got[row][k], stored[row][k], std::string(row) + "." + k);
  for (const char* k : {"F", "p"}) expect_same(got["model"][k], stored["model"][k], std::string("model.") + k);
  for (const char* k : {"r2", "adj_r2", "pred_r2", "runs"}) expect_same(got[k], stored[k], k);
  EXPECT_EQ(got["lack_of_fit"].is_null(), stored["lack_of_fit"].is_null());
  if (!stored["lack_of_fit"].is_null())
    expect_same(got["lack_of_fit"]["p"], stored["lack_of_fit"]["p"], "lack_of_fit.p");
}

// A linear model in the nine coded factors (the paper's three big effects, D E I, and smaller ones).
double screening_model(const json& coded) {
  const std::map<std::string, double> beta{{"A", -1.5}, {"B", 1.1}, {"D", -1.9}, {"E", 1.7}, {"I", 4.1}, {"G", 0.1}};
  double y = 42.0;
  for (const auto& [s, b] : beta) y += b * coded.at(s).get<double>();
  return y;
}

double surface_model(const json& x) {
  const double d = x.at("D"), e = x.at("E"), i = x.at("I");
  return 42.5 - 0.96 * d + 0.40 * e + 0.56 * i - 0.89 * d * e + 1.03 * d * i + 1.64 * e * i + 0.34 * d * d +
         1.37 * e * e + 0.53 * i * i;
}

TEST_F(StageCsv, ScreeningAndSurfaceCsvRoundTripThroughDoeAnalyzeToTheStoredAnova) {
  run_stage(plan_screening(spec_), screening_model, 5,
            [&](const Runs& runs) { return stored(analyse_screening(spec_, runs)); });
  // The BB planned around the middle step of a path through the paper's Table 3 values.
  PathDesign path;
  path.moving = {"D", "E", "I"};
  for (const FactorValues& natural :
       {FactorValues{{"D", 0.9}, {"E", 0.1}, {"I", 0.1}}, FactorValues{{"D", 0.6}, {"E", 0.2}, {"I", 0.55}},
        FactorValues{{"D", 0.45}, {"E", 0.25}, {"I", 0.725}}})
    path.points.push_back({static_cast<int>(path.points.size()), {}, natural, 0.0, false});
  PathAnalysis walked;
  walked.best_step = 1;
  const StagePlan bb = plan_surface(spec_, path, walked.best_step);
  const auto design = bb.design.get<SurfaceDesign>();
  run_stage(bb, surface_model, 99, [&](const Runs& runs) { return stored(analyse_surface(spec_, runs, design)); });

  const json pb_fit = analyze_csv("pb");
  expect_same_anova(pb_fit, stored_analysis("pb"));
  EXPECT_EQ(pb_fit["runs"], 2 * 12 - 1);  // the failed run and both centre runs are left out
  EXPECT_EQ(pb_fit["runs_left_out"], json({{"not_done", 1}, {"center", 2}}));
  const json bb_fit = analyze_csv("bb");
  expect_same_anova(bb_fit, stored_analysis("bb"));
  EXPECT_EQ(bb_fit["runs"], 17);

  // The layout: bookkeeping, coded factors, the same factors in natural units, the response.
  std::istringstream lines(csv_["pb"]);
  std::string header, first;
  std::getline(lines, header);
  EXPECT_EQ(header.rfind("run_id,point,replicate,seed,status,point_type,A,B,C,D,E,F,G,H,I,A: poisson_ratio,", 0), 0u)
      << header;
  EXPECT_TRUE(header.ends_with(",I: jkr_surface_energy_J_m2,aor_deg")) << header;
  EXPECT_EQ(std::count(csv_["pb"].begin(), csv_["pb"].end(), '\n'), 1 + 2 * 13);
  EXPECT_NE(csv_["pb"].find(",failed,"), std::string::npos);
  EXPECT_TRUE(
      csv_["bb"].starts_with("run_id,point,replicate,seed,status,point_type,D,E,I,D: soil_soil_static_friction,"
                             "E: soil_soil_rolling_friction,I: jkr_surface_energy_J_m2,aor_deg\n"))
      << csv_["bb"].substr(0, 200);
  // The natural values are the ones the runs simulated: BB's centre is the path's middle step.
  std::getline(lines, first);
  const auto run = store_->run(std::stoll(first.substr(0, first.find(','))));
  ASSERT_TRUE(run);
  const json params = json::parse(run->params_json);
  const auto columns = cells(header), values = cells(first);
  ASSERT_EQ(columns.size(), values.size());
  for (const auto& f : spec_.factors) {
    const auto at = std::find(columns.begin(), columns.end(), f.symbol + ": " + f.parameter) - columns.begin();
    ASSERT_LT(static_cast<std::size_t>(at), columns.size()) << f.parameter;
    EXPECT_EQ(std::stod(values[static_cast<std::size_t>(at)]), params[f.parameter].get<double>())
        << f.parameter;  // bit for bit
  }
  EXPECT_NE(csv_["bb"].find(",center,0,0,0,0.6,0.2,0.55,"), std::string::npos) << csv_["bb"];

  // The built binary reads the same file and reports what it left out.
  const auto file =
      std::filesystem::temp_directory_path() / ("soilcal_stage_csv_" + std::to_string(::getpid()) + "_pb.csv");
  const std::string cmd =
      std::string(SOILCAL_BINARY) + " doe analyze " + file.string() + " " + stage_csv_analyze_options(spec_, "pb");
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string text;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, pipe)) text.append(buf, n);
  EXPECT_EQ(pclose(pipe), 0) << text;
  EXPECT_NE(text.find("Left out: 1 runs not done, 2 centre runs"), std::string::npos) << text;
}

TEST_F(StageCsv, ValidationStageWithTwoRigsHasAResponseColumnPerRig) {
  std::vector<store::NewPoint> points{{R"({"level": 0, "normal_stress_kPa": 50})",
                                       to_json(spec_)["fixed"].dump(),
                                       {101, 102},
                                       R"({"rig": "shear", "preset": "quick", "normal_stress_kPa": 50})"},
                                      {R"({"level": -1})", "{}", {103}, R"({"rig": "aor", "preset": "quick"})"}};
  const auto stage_id = store_->create_stage(id_, "ds", "{}", points);
  ASSERT_TRUE(stage_id);
  finish_runs(
      *store_, *stage_id, [](const json& c) { return c.value("level", -1) < 0 ? 44.0 : 60.0; }, 3, 1, 0.0);
  auto r = client().Get(url("/stages/ds.csv"));
  ASSERT_EQ(r->status, 200) << r->body;
  std::istringstream lines(r->body);
  std::string header, rows[3];
  std::getline(lines, header);
  EXPECT_EQ(header, "run_id,point,replicate,seed,status,level,normal_stress_kPa,peak_shear_kPa,aor_deg");
  for (auto& row : rows) std::getline(lines, row);
  EXPECT_TRUE(rows[0].ends_with(",0,101,done,0,50,60,")) << rows[0];
  EXPECT_TRUE(rows[1].ends_with(",1,102,failed,0,50,,")) << rows[1];
  EXPECT_TRUE(rows[2].ends_with(",0,103,done,-1,,,44")) << rows[2];
}

TEST_F(StageCsv, UnknownCampaignOrStageIs404NamingItABadNameIs400) {
  auto c = client();
  auto no_campaign = c.Get("/api/campaigns/999/stages/pb.csv");
  ASSERT_EQ(no_campaign->status, 404);
  EXPECT_EQ(json::parse(no_campaign->body)["error"]["field"], "id");
  EXPECT_EQ(c.Get("/api/campaigns/abc/stages/pb.csv")->status, 400);
  ASSERT_TRUE(store_->create_stage(id_, "pb", plan_screening(spec_).design.dump(), plan_screening(spec_).points));
  auto no_stage = c.Get(url("/stages/bb.csv"));
  ASSERT_EQ(no_stage->status, 404);
  const json e = json::parse(no_stage->body)["error"];
  EXPECT_EQ(e["field"], "stage");
  EXPECT_NE(e["message"].get<std::string>().find("no stage 'bb' (has: pb)"), std::string::npos) << e;
  // Sent byte for byte (httplib's client would encode them).
  for (const char* bad :
       {"/stages/PB.csv", "/stages/pb%00.csv", "/stages/p%20b.csv", "/stages/pb.csv.csv", "/stages/%FF.csv"}) {
    const std::string raw =
        testing::raw_exchange(port_, "GET " + url(bad) + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
    EXPECT_EQ(testing::raw_status(raw), 400) << bad << " " << raw;
    EXPECT_EQ(json::parse(testing::raw_body(raw))["error"]["field"], "stage") << bad;
  }
  auto queued = c.Get(url("/stages/pb.csv"));  // queued runs: rows without responses
  ASSERT_EQ(queued->status, 200);
  EXPECT_NE(queued->body.find(",queued,"), std::string::npos);
  auto post = c.Post(url("/stages/pb.csv"), "", "application/json");
  EXPECT_EQ(post->status, 405);
  EXPECT_EQ(post->get_header_value("Allow"), "GET, HEAD");
  // The '.' of the route is not a wildcard: "pbxcsv" goes to the JSON route, a name no stage has.
  auto dotless = c.Get(url("/stages/pbxcsv"));
  EXPECT_EQ(dotless->status, 400);
  EXPECT_EQ(json::parse(dotless->body)["error"]["field"], "stage") << dotless->body;
}

}  // namespace
}  // namespace soilcal::service
