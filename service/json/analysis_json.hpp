#pragma once
/// JSON of the stages' designs and analyses (service/pipeline/analyses.hpp): what the store
/// keeps and the API and the page show. to_json writes every field; from_json reads them back
/// and throws nlohmann::json::exception naming the missing key.

#include <nlohmann/json.hpp>

#include "service/json/evidence_json.hpp"
#include "service/pipeline/analyses.hpp"

namespace soilcal::doe {
void to_json(nlohmann::json& j, const StrengthObservation& o);  ///< [sigma_kPa, tau_kPa]
void from_json(const nlohmann::json& j, StrengthObservation& o);
void to_json(nlohmann::json& j, const MohrCoulombEstimate& m);
void from_json(const nlohmann::json& j, MohrCoulombEstimate& m);
void to_json(nlohmann::json& j, const LevelResidual& l);
void from_json(const nlohmann::json& j, LevelResidual& l);
void to_json(nlohmann::json& j, const EnvelopeComparison& c);
void from_json(const nlohmann::json& j, EnvelopeComparison& c);
void to_json(nlohmann::json& j, const CandidateExplanation& c);
void from_json(const nlohmann::json& j, CandidateExplanation& c);
}  // namespace soilcal::doe

namespace soilcal::service {

#define SOILCAL_JSON_PAIR(T)                   \
  void to_json(nlohmann::json& j, const T& v); \
  void from_json(const nlohmann::json& j, T& v);
SOILCAL_JSON_PAIR(SampleStats)
SOILCAL_JSON_PAIR(ScreeningSizing)
SOILCAL_JSON_PAIR(PilotAnalysis)
SOILCAL_JSON_PAIR(ScreeningEffect)
SOILCAL_JSON_PAIR(Curvature)
SOILCAL_JSON_PAIR(ScreeningAnalysis)
SOILCAL_JSON_PAIR(PathPoint)
SOILCAL_JSON_PAIR(PathDesign)
SOILCAL_JSON_PAIR(PathStepResult)
SOILCAL_JSON_PAIR(PathAnalysis)
SOILCAL_JSON_PAIR(PathCheckDesign)
SOILCAL_JSON_PAIR(PathCheckAnalysis)
SOILCAL_JSON_PAIR(SeedNoise)
SOILCAL_JSON_PAIR(SurfaceSizing)
SOILCAL_JSON_PAIR(SurfaceDesign)
SOILCAL_JSON_PAIR(TargetSolution)
SOILCAL_JSON_PAIR(SurfaceObservation)
SOILCAL_JSON_PAIR(SurfaceAnalysis)
SOILCAL_JSON_PAIR(VerificationDesign)
SOILCAL_JSON_PAIR(VerificationAnalysis)
SOILCAL_JSON_PAIR(ResidualRecheck)
SOILCAL_JSON_PAIR(ShearValidationDesign)
SOILCAL_JSON_PAIR(ShearValidation)
SOILCAL_JSON_PAIR(EffectSeeds)
SOILCAL_JSON_PAIR(EffectsDesign)
SOILCAL_JSON_PAIR(EffectsAnalysis)
SOILCAL_JSON_PAIR(RecalibrationDesign)
SOILCAL_JSON_PAIR(Recalibration)
SOILCAL_JSON_PAIR(ConfirmationDesign)
SOILCAL_JSON_PAIR(Confirmation)
// the tillage stage's (defined in tillage_json.cpp)
SOILCAL_JSON_PAIR(TillageCondition)
SOILCAL_JSON_PAIR(TillageDesign)
SOILCAL_JSON_PAIR(TillageConditionResult)
SOILCAL_JSON_PAIR(TillageTrend)
SOILCAL_JSON_PAIR(TillageAnalysis)
#undef SOILCAL_JSON_PAIR

}  // namespace soilcal::service
