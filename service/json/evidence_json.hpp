#pragma once
/// JSON of the validation's evidence (doe/residual_check.hpp, doe/effect_evidence.hpp): the
/// residual check both ways (later stages read it back), the evidence report one way (stored for
/// the page and the API; the stages keep its outcome as typed fields).

#include <nlohmann/json.hpp>

#include "doe/agreement.hpp"
#include "doe/effect_attribution.hpp"
#include "doe/effect_evidence.hpp"
#include "doe/residual_check.hpp"

namespace soilcal::doe {

void to_json(nlohmann::json& j, const ObservableResidual& o);
void from_json(const nlohmann::json& j, ObservableResidual& o);
void to_json(nlohmann::json& j, const TestResidual& t);
void from_json(const nlohmann::json& j, TestResidual& t);
void to_json(nlohmann::json& j, const ResidualCheck& c);
void from_json(const nlohmann::json& j, ResidualCheck& c);

void to_json(nlohmann::json& j, const ObservableAgreement& a);
void from_json(const nlohmann::json& j, ObservableAgreement& a);
void to_json(nlohmann::json& j, const TestAgreement& t);
void from_json(const nlohmann::json& j, TestAgreement& t);
void to_json(nlohmann::json& j, const AgreementCheck& c);
void from_json(const nlohmann::json& j, AgreementCheck& c);

void to_json(nlohmann::json& j, const Interval& i);  ///< [low, high]
/// {"low", "high", "level", "open_low", "open_high", "dispersion"}
void to_json(nlohmann::json& j, const ValueInterval& i);
void from_json(const nlohmann::json& j, ValueInterval& i);
/// {"sd", "df"}: the sd of one point, which people read (the variance is its square)
void to_json(nlohmann::json& j, const PointVariance& v);
void from_json(const nlohmann::json& j, PointVariance& v);
void to_json(nlohmann::json& j, const SignaturePrecision& p);
void to_json(nlohmann::json& j, const SeparationPoint& p);
void to_json(nlohmann::json& j, const Separation& s);
void to_json(nlohmann::json& j, const CandidateEvidence& c);
void to_json(nlohmann::json& j, const EvidenceReport& r);
void to_json(nlohmann::json& j, const CandidateSignature& s);

/// The outcome's name back (to_string's inverse); throws std::invalid_argument for another name.
EvidenceOutcome evidence_outcome(const std::string& name);
/// The verdict's name back (to_string's inverse); throws std::invalid_argument for another name.
Agreement agreement(const std::string& name);

}  // namespace soilcal::doe
