#pragma once
// Blob encodings of the record vectors (internal to db/): parameter vectors are n little-endian
// float64; per-criterion verdicts are n float64 margins followed by n pass bytes (0 or 1).

#include <string>
#include <vector>

#include "clearance/runner/records.h"
#include "db/sqlite_util.h"

namespace clearrig::db {

/// Appends the verdict encoding of v to out.
inline void AppendVerdicts(const std::vector<clearance::CriterionVerdict>& v,
                           std::vector<unsigned char>& out) {
  std::vector<double> margins(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) margins[k] = v[k].margin;
  AppendDoubles(margins, out);
  for (const auto& c : v) out.push_back(c.pass ? 1 : 0);
}

/// Decodes the verdict encoding; throws DbError when the size is not 9 bytes per criterion.
inline std::vector<clearance::CriterionVerdict> DecodeVerdicts(
    const std::vector<unsigned char>& bytes) {
  if (bytes.size() % 9 != 0)
    throw DbError("corrupt verdict blob of " + std::to_string(bytes.size()) + " bytes");
  const std::size_t n = bytes.size() / 9;
  std::vector<double> margins = DecodeDoubles(bytes.data(), 8 * n);
  std::vector<clearance::CriterionVerdict> v(n);
  for (std::size_t k = 0; k < n; ++k) {
    v[k].margin = margins[k];
    v[k].pass = bytes[8 * n + k] != 0;
  }
  return v;
}

}  // namespace clearrig::db
