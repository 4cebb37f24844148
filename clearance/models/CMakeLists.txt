# Aircraft models, SCAS laws and closed-loop assembly (core: Eigen, yaml-cpp, muparser only).
set(models_data
  QtwDataJson=${CMAKE_CURRENT_SOURCE_DIR}/data/qtw_longitudinal.json
  Mh1000DataJson=${CMAKE_CURRENT_SOURCE_DIR}/data/mh1000_longitudinal.json)
set(models_embedded ${CMAKE_CURRENT_BINARY_DIR}/embedded_data.cc)
add_custom_command(
  OUTPUT ${models_embedded}
  COMMAND ${CMAKE_COMMAND} "-DOUT=${models_embedded}" "-DFILES=${models_data}" -P ${CMAKE_CURRENT_SOURCE_DIR}/data/embed.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/embed.cmake
          ${CMAKE_CURRENT_SOURCE_DIR}/data/qtw_longitudinal.json
          ${CMAKE_CURRENT_SOURCE_DIR}/data/mh1000_longitudinal.json
  COMMENT "Embedding model data (QTW, MH1000 JSON)"
  VERBATIM)

add_library(clearance_models
  ${models_embedded}
  aircraft_model.cc
  parameter.cc
  pi_rate_law.cc
  pi_rate_scas.cc
  scas.cc
  static_feedback_scas.cc
  qtw_model.cc
  mh1000_model.cc
  fast_evaluator.cc
  discrete_scas.cc
  expression_model.cc
  tabulated_model.cc
  model_registry.cc
)
clearrig_core_library(clearance_models)
target_link_libraries(clearance_models PUBLIC clearance_lti yaml-cpp muparser::muparser)
