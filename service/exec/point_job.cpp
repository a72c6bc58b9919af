#include "service/exec/point_job.hpp"

#include <chrono>
#include <stdexcept>

#include "core/rigs/presets.hpp"
#include "service/campaign/tillage_request.hpp"
#include "service/exec/run_provenance.hpp"
#include "service/json/rig_json.hpp"
#include "service/json/tillage_json.hpp"

namespace soilcal::service {
using nlohmann::json;

json to_json(const PointJob& j) {
  return {{"run_id", j.run_id},
          {"campaign_id", j.campaign_id},
          {"rig", j.rig},
          {"preset", j.preset},
          {"parameters", j.parameters},
          {"seed", j.seed},
          {"time_limit_s", j.time_limit_s},
          {"normal_stress_kPa", j.normal_stress_kPa},
          {"aor_estimator", j.aor_estimator},
          {"rolling", j.rolling},
          {"shear_rig", j.shear_rig},
          {"depth_m", j.depth_m},
          {"speed_m_s", j.speed_m_s},
          {"tool", j.tool},
          {"attempt", j.attempt}};
}

PointJob point_job_from_json(const json& j) {
  PointJob p;
  try {
    p.run_id = j.value("run_id", std::int64_t{0});
    p.campaign_id = j.value("campaign_id", std::int64_t{0});
    p.rig = j.value("rig", std::string("aor"));
    p.preset = j.value("preset", std::string("quick"));
    p.parameters = j.value("parameters", json::object());
    p.seed = j.value("seed", std::uint64_t{1});
    p.time_limit_s = j.value("time_limit_s", 900.0);
    p.normal_stress_kPa = j.value("normal_stress_kPa", 0.0);
    p.aor_estimator = j.value("aor_estimator", std::string());
    p.rolling = j.value("rolling", std::string());
    p.shear_rig = j.value("shear_rig", std::string());
    p.depth_m = j.value("depth_m", 0.0);
    p.speed_m_s = j.value("speed_m_s", 0.0);
    p.tool = j.value("tool", json());
    p.attempt = j.value("attempt", 1);
  } catch (const json::exception& e) {
    throw std::invalid_argument(std::string("point spec: ") + e.what());
  }
  return p;
}

json to_json(const PointResult& r) {
  return {{"run_id", r.run_id}, {"ok", r.ok},       {"response", r.response},
          {"result", r.result}, {"error", r.error}, {"wall_s", r.wall_s}};
}

PointResult point_result_from_json(const json& j) {
  PointResult r;
  r.run_id = j.at("run_id").get<std::int64_t>();
  r.ok = j.at("ok").get<bool>();
  r.response = j.value("response", 0.0);
  r.result = j.value("result", json::object());
  r.error = j.value("error", std::string());
  r.wall_s = j.value("wall_s", 0.0);
  return r;
}

namespace {

// One rig run's result, response and error in `out`.
void run_aor_job(const PointJob& job, const core::SoilParameters& params, core::Preset preset,
                 const core::RunControl& control, PointResult& out) {
  core::AorSpec spec = core::aor_preset(preset);
  if (!job.aor_estimator.empty()) spec.response = core::heap_estimator_from_name(job.aor_estimator);
  if (!job.rolling.empty()) spec.rolling = core::rolling_choice_from_name(job.rolling);
  const core::AorResult r = core::run_aor(spec, params, job.seed, control);
  out.result = to_json(r);
  out.result["provenance"] = run_provenance(spec.threads, job.attempt);
  out.ok = r.ok;
  out.response = r.response_deg.value_or(0.0);
  if (!r.ok) out.error = r.cancelled ? "cancelled" : r.error;
}

void run_shear_job(const PointJob& job, const core::SoilParameters& params, core::Preset preset,
                   const core::RunControl& control, PointResult& out) {
  if (!(job.normal_stress_kPa > 0.0 && job.normal_stress_kPa <= 10000.0))
    throw std::invalid_argument("normal_stress_kPa must be in (0, 10000] for the shear rig");
  core::ShearSpec spec = core::shear_preset(
      preset, job.shear_rig.empty() ? core::ShearResolution::preset : core::shear_resolution_from_name(job.shear_rig));
  if (!job.rolling.empty()) spec.rolling = core::rolling_choice_from_name(job.rolling);
  const core::ShearResult r = core::run_shear(spec, params, 1e3 * job.normal_stress_kPa, job.seed, control);
  out.result = to_json(r);
  out.result["provenance"] = run_provenance(spec.threads, job.attempt);
  out.ok = r.ok;
  out.response = r.peak_shear_Pa / 1e3;
  if (!r.ok) out.error = r.cancelled ? "cancelled" : r.error;
}

void run_tillage_job(const PointJob& job, const core::SoilParameters& params, const core::RunControl& control,
                     PointResult& out) {
  const std::vector<core::Triangle> tool =
      job.tool.is_null() ? std::vector<core::Triangle>{} : triangles_from_json(job.tool);
  const core::TillageSpec spec =
      tillage_rig_spec(job.preset, job.rolling.empty() ? "epsd" : job.rolling, {job.depth_m, job.speed_m_s}, tool);
  const core::TillageResult r = core::run_tillage(spec, params, job.seed, control);
  out.result = to_json(r);
  out.result["provenance"] = run_provenance(spec.threads, job.attempt);
  out.ok = r.ok;
  out.response = r.draft_N.mean;
  if (!r.ok) out.error = r.cancelled ? "cancelled" : r.error;
}

}  // namespace

PointResult run_point(const PointJob& job, const ProgressSink& progress, const std::atomic<bool>& cancel) {
  PointResult out;
  out.run_id = job.run_id;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    if (job.rig != "aor" && job.rig != "shear" && job.rig != "tillage")
      throw std::invalid_argument("rig '" + job.rig + "' is not available (allowed: aor, shear, tillage)");
    const core::SoilParameters params = soil_parameters_from_json(job.parameters);
    const core::Preset preset = core::preset_from_name(job.preset);
    core::RunControl control;
    control.cancel = &cancel;
    if (progress) control.progress = [&](std::string_view phase, double f) { progress(f, std::string(phase)); };
    if (job.rig == "aor") run_aor_job(job, params, preset, control, out);
    else if (job.rig == "shear") run_shear_job(job, params, preset, control, out);
    else run_tillage_job(job, params, control, out);
  } catch (const std::exception& e) {
    out.ok = false;
    out.error = e.what();
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace soilcal::service
