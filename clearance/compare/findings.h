#pragma once
// Stage findings: what failed in a stored stage and how much of its box each label covers. The
// comparison report (compare.h) and the JUnit report (junit.h) both state their findings from
// these functions, so the two reports cannot disagree on a volume or on which point is worst.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "clearance/compare/stored_run.h"

namespace clearance::compare {

/// Active dimensions of the box maps of `a` and `b` (two runs of one stage, or the same stage
/// twice): the stage range of `a` is not empty along it and some box of either extends along it.
std::vector<std::size_t> ActiveDims(const StoredStage& a, const StoredStage& b);

/// True when box `x` has bounds for all `np` parameters.
bool BoxFits(const BoxRecord& x, std::size_t np);

/// Volume of box `x` (or of its intersection with `y` when given) on `dims`, as a fraction of
/// the box of `stage`: the product over dims of the overlap length over the stage range; 0 when
/// the overlap is empty along any of them.
double BoxVolume(const BoxRecord& x, const BoxRecord* y, const StoredStage& stage,
                 const std::vector<std::size_t>& dims);

/// Fractions of the box of `box_of` covered by the boxes of `st` labelled cleared,
/// not_cleared and undetermined (index = BoxLabel), on `dims`; boxes that do not fit skipped.
std::array<double, 3> LabelFractions(const StoredStage& st, const StoredStage& box_of,
                                     const std::vector<std::size_t>& dims);

/// Parameters that take more than one value over the stage's samples (a grid's axes); all of
/// them when there are fewer than two samples.
std::vector<std::size_t> VaryingDims(const StoredStage& st);

/// Samples that fail criterion `k`, lowest margin first (a NaN margin counts as -inf; ties
/// keep index order).
std::vector<const SampleRecord*> FailingSamples(const StoredStage& st, std::size_t k);

/// Boxes not labelled cleared (fitting the stage's parameters): not_cleared before
/// undetermined, then by centre margin (NaN last).
std::vector<const BoxRecord*> UnclearedBoxes(const StoredStage& st);

/// Design points whose peak of `curve` is not below 1, highest peak first; `*total` is the
/// number of design points with that curve.
std::vector<const StoredMuPeak*> MuPeaksNotBelowOne(const StoredStage& st, const std::string& curve,
                                                    std::size_t* total);

/// HIL runs with verdict "fail", lowest rig margin first.
std::vector<const StoredHilRun*> FailedHilRuns(const StoredStage& st);

}  // namespace clearance::compare
