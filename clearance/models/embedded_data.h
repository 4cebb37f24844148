#pragma once
// Project data compiled into the library (no file is read at run time for built-in models).

#include <string_view>

namespace clearance::models {

/// JSON text of clearance/models/data/qtw_longitudinal.json (seed 002 appendix tables).
std::string_view QtwDataJson();
/// JSON text of clearance/models/data/mh1000_longitudinal.json (seed 000, Eq. 18, Tables 2-4).
std::string_view Mh1000DataJson();

}  // namespace clearance::models
