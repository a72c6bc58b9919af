# soilcal_doe: designs, regression, ANOVA, optimisation and residual diagnosis.
add_library(soilcal_doe
  factor.cpp
  design.cpp
  designs/plackett_burman.cpp
  designs/box_behnken.cpp
  designs/central_composite.cpp
  designs/factorial.cpp
  term.cpp
  least_squares.cpp
  anova.cpp
  backward_elimination.cpp
  steepest_path.cpp
  desirability.cpp
  solve_target.cpp
  term_diagnosis.cpp
  csv_table.cpp
  hypothesis_tests.cpp
  shear_envelope.cpp
  effect_attribution.cpp
  power.cpp
  prediction_precision.cpp
  error_term.cpp
  residual_check.cpp
  scatter_model.cpp
  minimise_1d.cpp
  agreement.cpp
  signature_curve.cpp
  evidence_planning.cpp
  effect_evidence.cpp
)
target_include_directories(soilcal_doe PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(soilcal_doe PUBLIC Eigen3::Eigen PRIVATE GSL::gsl NLopt::nlopt_cxx)
