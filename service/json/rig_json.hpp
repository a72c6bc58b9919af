#pragma once
/// JSON views of rig inputs and results (parameter sets by the paper's names).

#include <nlohmann/json.hpp>
#include <optional>

#include "core/rigs/aor_rig.hpp"
#include "core/rigs/shear_rig.hpp"
#include "core/rigs/svg.hpp"
#include "doe/shear_envelope.hpp"

namespace soilcal::service {

/// Reads a parameter set {"soil_soil_static_friction": 0.6, ...}; missing names keep Table 6
/// values. Throws std::invalid_argument naming an unknown field or a value out of range.
core::SoilParameters soil_parameters_from_json(const nlohmann::json& j);
nlohmann::json to_json(const core::SoilParameters& p);

/// The AoR result: aor_deg, aor_sd_deg, sectors_deg, silhouette, heap size, particles, times,
/// and `estimators`: {name: {deg (null: nothing to fit), spread_deg (within the heap), count,
/// parts_deg}} for every heap estimator (core/rigs/heap_measure.hpp);
/// with `heap_points` the final particle centres and radii (mm, rounded) for pictures.
nlohmann::json to_json(const core::AorResult& r, bool heap_points = true);

/// The Mohr-Coulomb envelopes of a shear series' peak and residual strengths (doe::fit_envelope,
/// kPa); none for a failed series.
struct ShearEnvelopes {
  doe::MohrCoulombEstimate peak, residual;
};
std::optional<ShearEnvelopes> shear_envelopes(const core::ShearSeriesResult& r);
/// An envelope as the line core's picture draws.
core::EnvelopeLine envelope_line(const doe::MohrCoulombEstimate& m);

/// The direct shear series in kPa: points [{normal_stress_kPa, peak_shear_kPa, residual_shear_kPa,
/// inertial_number, warnings}], cohesion_kPa (and its se), friction_angle_deg, r2 (peak envelope),
/// residual fit; the envelopes are null for a failed series.
nlohmann::json to_json(const core::ShearSeriesResult& r);
/// One direct shear test in kPa and mm: normal_stress_kPa, peak_shear_kPa, residual_shear_kPa,
/// inertial_number, warnings, particles, times; with `curve` the stress-displacement curve.
nlohmann::json to_json(const core::ShearResult& r, bool curve = true);

}  // namespace soilcal::service
