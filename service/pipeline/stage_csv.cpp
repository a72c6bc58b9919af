#include "service/pipeline/stage_csv.hpp"

#include <algorithm>
#include <charconv>
#include <nlohmann/json.hpp>

#include "service/pipeline/stage_kind.hpp"
#include "store/states.hpp"

namespace soilcal::service {
using nlohmann::json;

namespace {

// The shortest text that reads back to the same double (C++17 to_chars): 0.3, not 0.29999999999999999.
std::string number(double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::string();
}

// A cell: numbers exactly, text without the characters that would split or quote it (the doe
// reader, like a plain spreadsheet import, does not unquote).
std::string cell(const json& v) {
  if (v.is_number()) return number(v.get<double>());
  std::string s = v.is_string() ? v.get<std::string>() : v.is_null() ? std::string() : v.dump();
  std::replace_if(
      s.begin(), s.end(), [](char c) { return c == ',' || c == '"' || c == '\n' || c == '\r'; }, ';');
  return s;
}

std::string response_column(const std::string& rig) {
  if (rig == "aor") return "aor_deg";
  if (rig == "shear") return "peak_shear_kPa";
  return rig + "_response";
}

struct Run {
  const store::RunRecord* record;
  json coded, params;
  std::string response_column;
};

// The columns of the table: coded keys (the spec's factors first, in its order), the factors
// among them (for their natural-unit columns), and the response columns in order of appearance.
struct Layout {
  std::vector<std::string> coded;
  std::vector<const FactorSpec*> factors;
  std::vector<std::string> responses;
  bool point_types = false;
};

Layout layout_of(const CampaignSpec& spec, const std::vector<Run>& runs, const json& design) {
  Layout l;
  auto add = [](std::vector<std::string>& list, const std::string& s) {
    if (std::find(list.begin(), list.end(), s) == list.end()) list.push_back(s);
  };
  for (const auto& f : spec.factors)
    if (std::any_of(runs.begin(), runs.end(), [&](const Run& r) { return r.coded.contains(f.symbol); })) {
      l.coded.push_back(f.symbol);
      l.factors.push_back(&f);
    }
  for (const auto& r : runs) {
    for (const auto& [key, value] : r.coded.items()) add(l.coded, key);
    add(l.responses, r.response_column);
  }
  l.point_types = design.contains("runs") && design["runs"].is_array();
  return l;
}

std::string point_type(const json& design, int point) {
  if (point < 0 || static_cast<std::size_t>(point) >= design["runs"].size()) return "";
  return design["runs"][static_cast<std::size_t>(point)].value("point_type", "");
}

}  // namespace

std::string stage_csv(const CampaignSpec& spec, const store::StageRecord& stage,
                      const std::vector<store::RunRecord>& runs) {
  const json design = stage.design_json.empty() ? json::object() : json::parse(stage.design_json);
  std::vector<Run> rows;
  for (const auto& r : runs) {
    const json test = json::parse(r.test_json);
    rows.push_back({&r, json::parse(r.coded_json), json::parse(r.params_json),
                    response_column(test.is_object() ? test.value("rig", spec.rig) : spec.rig)});
  }
  const Layout l = layout_of(spec, rows, design);

  std::string out = "run_id,point,replicate,seed,status";
  if (l.point_types) out += ",point_type";
  for (const auto& c : l.coded) out += "," + c;
  for (const auto* f : l.factors) out += "," + f->symbol + ": " + f->parameter;
  for (const auto& c : l.responses) out += "," + c;
  out += '\n';
  for (const auto& row : rows) {
    const store::RunRecord& r = *row.record;
    out += std::to_string(r.id) + ',' + std::to_string(r.point_index) + ',' + std::to_string(r.replicate) + ',' +
           std::to_string(r.seed) + ',' + r.status;
    if (l.point_types) out += ',' + point_type(design, r.point_index);
    for (const auto& c : l.coded) out += ',' + cell(row.coded.value(c, json()));
    for (const auto* f : l.factors) out += ',' + cell(row.params.value(f->parameter, json()));
    for (const auto& c : l.responses)
      out += ',' + (c == row.response_column && r.status == store::to_string(store::RunState::done) && r.response
                        ? number(*r.response)
                        : std::string());
    out += '\n';
  }
  return out;
}

std::string stage_csv_analyze_options(const CampaignSpec& spec, const std::string& stage) {
  const std::string response = " --response " + response_column(spec.rig);
  const auto id = parse_stage_name(stage);
  if (id && id->kind == StageKind::screening) return "--model linear --skip-center" + response;
  if (id && id->kind == StageKind::surface) return "--model quadratic" + response;
  return "";
}

}  // namespace soilcal::service
