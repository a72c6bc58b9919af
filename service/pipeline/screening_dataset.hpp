#pragma once
/// The screening's runs as a doe dataset, shared by the screening analysis and the path's fit.
/// (Apart from stages.hpp so that headers included beside cpp-httplib stay free of Eigen.)

#include <vector>

#include "doe/factor.hpp"
#include "doe/least_squares.hpp"
#include "service/pipeline/stages.hpp"

namespace soilcal::service {

/// The screening runs as a dataset (factorial runs only; centre responses optionally returned).
doe::Dataset screening_dataset(const CampaignSpec& spec, const Runs& runs,
                               std::vector<double>* center_responses = nullptr);
/// The spec's factors as doe factors (symbol, PB low and high).
std::vector<doe::Factor> doe_factors(const CampaignSpec& spec);

}  // namespace soilcal::service
