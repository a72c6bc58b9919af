#include "service/json/rig_json.hpp"

#include <cmath>
#include <stdexcept>

namespace soilcal::service {
using nlohmann::json;

core::SoilParameters soil_parameters_from_json(const json& j) {
  if (!j.is_object()) throw std::invalid_argument("parameters: must be an object of name: value");
  core::SoilParameters p;
  for (const auto& [name, value] : j.items()) {
    if (!value.is_number()) throw std::invalid_argument("parameters." + name + ": must be a number");
    core::set_parameter(p, name, value.get<double>());  // names the field and its range on error
  }
  p.validate();
  return p;
}

json to_json(const core::SoilParameters& p) {
  json j = json::object();
  for (const auto& info : core::parameter_table()) j[std::string(info.name)] = p.*(info.field);
  return j;
}

namespace {
json optional_list(const std::vector<std::optional<double>>& v) {
  json a = json::array();
  for (const auto& x : v) a.push_back(x ? json(*x) : json(nullptr));
  return a;
}
double round_to(double v, double unit) { return std::round(v / unit) * unit; }
// bonds of one direct shear test (core/rigs/bonding.hpp): formed after consolidation, broken while shearing
json bond_json(const core::ShearResult& r) {
  return {{"enabled", r.bonds_enabled},
          {"formed", r.bonds_formed},
          {"broken", r.bonds_broken},
          {"broken_normal", r.bonds_broken_normal},
          {"broken_shear", r.bonds_broken_shear},
          {"disk_radius_mm", 1e3 * r.bond_disk_radius_m}};
}
}  // namespace

json to_json(const core::AorResult& r, bool heap_points) {
  json j{{"ok", r.ok},
         {"preset", r.preset},
         {"seed", r.seed},
         {"aor_deg", r.aor_deg},
         {"aor_sd_deg", r.aor_sd_deg},
         {"sectors_deg", optional_list(r.sectors_deg)},
         {"silhouette_deg", r.silhouette_deg},
         {"silhouette_flanks_deg", optional_list(r.silhouette_flanks_deg)},
         {"heap_height_m", r.heap_height_m},
         {"base_radius_m", r.base_radius_m},
         {"fill_height_m", r.fill_height_m},
         {"column_stands", r.column_stands},
         {"particles", r.particles},
         {"mass_kg", r.mass_kg},
         {"sim_time_s", r.sim_time_s},
         {"wall_s", r.wall_s},
         {"steps", r.steps},
         {"time_step_s", r.time_step_s},
         {"rayleigh_time_step_s", r.rayleigh_time_step_s},
         {"settled", r.final_settled}};
  json est = json::object();
  for (const core::HeapEstimate& e : r.estimates)
    est[std::string(core::heap_estimator_name(e.estimator))] = {{"deg", e.deg ? json(*e.deg) : json()},
                                                                {"spread_deg", e.spread_deg},
                                                                {"count", e.count},
                                                                {"parts_deg", optional_list(e.parts_deg)}};
  j["estimators"] = est;
  j["response_estimator"] = core::heap_estimator_name(r.response);
  j["response_deg"] = r.response_deg ? json(*r.response_deg) : json();
  if (r.rest_drift_deg)
    j["rest_check"] = {{"drift_deg", *r.rest_drift_deg}, {"ke_per_particle_J", r.rest_check_ke_per_particle_J}};
  if (!r.ok) j["error"] = r.error;
  if (heap_points) {
    json pts = json::array();
    for (std::size_t i = 0; i < r.positions_m.size(); ++i)
      pts.push_back({round_to(1e3 * r.positions_m[i].x, 0.1), round_to(1e3 * r.positions_m[i].y, 0.1),
                     round_to(1e3 * r.positions_m[i].z, 0.1), round_to(1e3 * r.radii_m[i], 0.01)});
    j["heap_points_mm"] = pts;  // x, y, z, radius
  }
  return j;
}

json to_json(const core::ShearResult& r, bool curve) {
  json j{{"ok", r.ok},
         {"normal_stress_kPa", r.normal_stress_target_Pa / 1e3},
         {"normal_stress_measured_kPa", r.normal_stress_mean_Pa / 1e3},
         {"peak_shear_kPa", r.peak_shear_Pa / 1e3},
         {"residual_shear_kPa", r.residual_shear_Pa / 1e3},
         {"peak_displacement_mm", 1e3 * r.peak_displacement_m},
         {"inertial_number", r.inertial_number},
         {"warnings", r.warnings},
         {"particles", r.particles},
         {"consolidated", r.consolidated},
         {"specimen_height_mm", 1e3 * r.specimen_height_m},
         {"sim_time_s", r.sim_time_s},
         {"wall_s", r.wall_s},
         {"steps", r.steps},
         {"seed", r.seed},
         {"bonds", bond_json(r)}};
  if (!r.ok) j["error"] = r.error;
  if (curve) {
    json d = json::array(), tau = json::array();
    for (const auto& c : r.curve) {
      d.push_back(std::round(1e4 * c.displacement_m) / 10.0);            // mm, 0.1 mm
      tau.push_back(std::round(10.0 * c.shear_stress_Pa / 1e3) / 10.0);  // kPa, 0.1 kPa
    }
    j["curve"] = {{"displacement_mm", d}, {"shear_kPa", tau}};
    if (r.bonds_enabled) j["curve"]["intact_bonds"] = r.intact_bonds;  // one per curve point
  }
  return j;
}

std::optional<ShearEnvelopes> shear_envelopes(const core::ShearSeriesResult& r) {
  if (!r.ok) return std::nullopt;
  std::vector<doe::StrengthObservation> peak, residual;
  for (const auto& p : r.points) {
    peak.push_back({p.normal_stress_target_Pa / 1e3, p.peak_shear_Pa / 1e3});
    residual.push_back({p.normal_stress_target_Pa / 1e3, p.residual_shear_Pa / 1e3});
  }
  return ShearEnvelopes{doe::fit_envelope(peak), doe::fit_envelope(residual)};
}

core::EnvelopeLine envelope_line(const doe::MohrCoulombEstimate& m) {
  return {m.cohesion_kPa * 1e3, m.friction_angle_deg, m.r2};
}

json to_json(const core::ShearSeriesResult& r) {
  json points = json::array();
  for (const auto& p : r.points)
    points.push_back({{"normal_stress_kPa", p.normal_stress_target_Pa / 1e3},
                      {"normal_stress_measured_kPa", p.normal_stress_mean_Pa / 1e3},
                      {"peak_shear_kPa", p.peak_shear_Pa / 1e3},
                      {"residual_shear_kPa", p.residual_shear_Pa / 1e3},
                      {"peak_displacement_mm", 1e3 * p.peak_displacement_m},
                      {"inertial_number", p.inertial_number},
                      {"warnings", p.warnings},
                      {"particles", p.particles},
                      {"ok", p.ok},
                      {"error", p.error},
                      {"bonds", bond_json(p)}});
  const auto envelopes = shear_envelopes(r);
  auto envelope = [&](const doe::MohrCoulombEstimate& m) {
    return json{{"cohesion_kPa", m.cohesion_kPa},
                {"cohesion_se_kPa", m.cohesion_se_kPa},
                {"friction_angle_deg", m.friction_angle_deg},
                {"r2", m.r2}};
  };
  json j{{"ok", r.ok}, {"points", points}, {"wall_s", r.wall_s}};
  if (envelopes) {
    j.update(envelope(envelopes->peak));
    j["residual"] = envelope(envelopes->residual);
  } else {
    for (const char* k : {"cohesion_kPa", "friction_angle_deg", "r2", "residual"}) j[k] = nullptr;
  }
  if (!r.ok) j["error"] = r.error;
  return j;
}

}  // namespace soilcal::service
