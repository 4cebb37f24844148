#pragma once
// Registration of the method families built into the core runner.

namespace clearance {

/// nominal and grid.
void RegisterBuiltinMethods();
/// polynomial (seed 001).
void RegisterPolynomialMethod();
/// probabilistic (seed 000).
void RegisterProbabilisticMethod();
/// mu (seeds 002 and 004).
void RegisterMuMethod();
/// hil (flies points through a PointFlier).
void RegisterHilMethod();

}  // namespace clearance
