soilcal_test(doe_tests
  paper_tables.cpp
  paper_anova_test.cpp
  design_test.cpp
  model_test.cpp
  response_surface_test.cpp
  validation_statistics_test.cpp
  power_test.cpp
  prediction_precision_test.cpp
)
target_link_libraries(doe_tests PRIVATE soilcal_doe nlohmann_json::nlohmann_json)

soilcal_test(doe_evidence_tests effect_evidence_test.cpp agreement_test.cpp residual_check_test.cpp scatter_model_test.cpp)
target_link_libraries(doe_evidence_tests PRIVATE soilcal_doe GSL::gsl)
