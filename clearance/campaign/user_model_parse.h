#pragma once
// Campaign-file sections of user models and user control laws: YAML -> the plain configs of
// clearance/models (ExpressionModelConfig, TabulatedModelConfig, StaticFeedbackConfig,
// PiRateScasConfig) -> the constructed, validated types. See docs/campaign.md ("User models").

#include "clearance/models/aircraft_model.h"
#include "clearance/models/expression_model.h"
#include "clearance/models/pi_rate_law.h"
#include "clearance/models/scas.h"
#include "clearance/models/static_feedback_scas.h"
#include "clearance/models/tabulated_model.h"
#include "clearance/util/yaml_view.h"

namespace clearance {

/// The keys of `model: {expression: {...}}` as an ExpressionModelConfig. Checks names, shapes and
/// parameter boxes; throws InputError at the offending node (unknown keys with a suggestion).
models::ExpressionModelConfig ParseExpressionModelConfig(const YamlView& node);
/// Builds the expression model of `node` (compiles every entry). Throws InputError; an entry that
/// does not compile is reported at that entry's YAML node.
models::ModelPtr ParseExpressionModel(const YamlView& node);

/// The keys of `model: {tabulated: {...}}` as a TabulatedModelConfig. Throws InputError.
models::TabulatedModelConfig ParseTabulatedModelConfig(const YamlView& node);
/// Builds the tabulated model of `node`. Throws InputError.
models::ModelPtr ParseTabulatedModel(const YamlView& node);

/// The keys of `scas: {static_feedback: {...}}` as a StaticFeedbackConfig. Throws InputError.
models::StaticFeedbackConfig ParseStaticFeedbackConfig(const YamlView& node);
/// The keys of `scas: {pi_rate: {...}}` as a PiRateScasConfig. Throws InputError.
models::PiRateScasConfig ParsePiRateConfig(const YamlView& node);

}  // namespace clearance
