#pragma once
// The method families of the core runner: one factory per family, selected by BuildMethods
// (method.h) from the stage's MethodKind. The set is closed (MethodKind lists it); a new family
// is a new MethodKind, a factory here and a case in BuildMethods.

#include "clearance/runner/method.h"

namespace clearance {

/// nominal: the nominal point only.
MethodPtr MakeNominalMethod(const StageSpec& stage, const CampaignSpec& campaign);
/// grid: a full-factorial grid over the stage's axes.
MethodPtr MakeGridMethod(const StageSpec& stage, const CampaignSpec& campaign);
/// polynomial (seed 001).
MethodPtr MakePolynomialMethod(const StageSpec& stage, const CampaignSpec& campaign);
/// probabilistic (seed 000).
MethodPtr MakeProbabilisticMethod(const StageSpec& stage, const CampaignSpec& campaign);
/// mu (seeds 002 and 004).
MethodPtr MakeMuMethod(const StageSpec& stage, const CampaignSpec& campaign);
/// hil (flies points through a PointFlier).
MethodPtr MakeHilMethod(const StageSpec& stage, const CampaignSpec& campaign);

}  // namespace clearance
