#pragma once
// Reads of the packed sample chunks of a stage (internal to db/): the stored indices, and the
// samples ranked by min_margin (lowest first) with a verdict filter, reading only the ranking
// prefix of each chunk and then the few selected samples.

#include <cstdint>
#include <vector>

#include "clearance/results/records.h"
#include "db/codec.h"
#include "db/sqlite_util.h"

namespace clearrig::db {

/// Most samples one chunk row holds; larger batches are split.
inline constexpr std::size_t kChunkSamples = 4096;

/// Which samples a ranked read returns.
enum class PassFilter { kFailing, kPassing, kAll };

/// All sample indices stored for the stage, ascending. np/nc: the stage's parameter and
/// criterion counts. Throws DbError on a chunk whose size does not match.
std::vector<std::int64_t> StoredSampleIndices(Connection& c, std::int64_t stage_id,
                                              std::size_t np, std::size_t nc);

/// Samples of the stage passing `filter`, ordered by min_margin ascending (NaN first, ties by
/// index), from position `offset`, at most `limit` (limit < 0: all). *total receives the number
/// matching the filter.
std::vector<clearance::SampleRecord> RankedSamples(Connection& c, std::int64_t stage_id,
                                                   std::size_t np, std::size_t nc,
                                                   PassFilter filter, std::int64_t limit,
                                                   std::int64_t offset, std::int64_t* total);

/// Calls f(sample) for every stored sample of the stage in chunk order (whole chunks decoded).
template <typename F>
void ForEachSample(Connection& c, std::int64_t stage_id, std::size_t np, std::size_t nc, F&& f) {
  Statement& s = c.Use("SELECT n, data FROM sample_chunks WHERE stage_id = ?1 ORDER BY first_idx, id");
  s.Bind(1, stage_id);
  while (s.Step()) {
    const ChunkLayout L{static_cast<std::size_t>(s.Int(0)), np, nc};
    const std::vector<unsigned char> data = s.Bytes(1);
    if (data.size() != L.total_bytes())
      throw DbError("results database '" + c.path() + "': corrupt sample chunk of stage " +
                    std::to_string(stage_id));
    for (std::size_t i = 0; i < L.n; ++i) f(DecodeChunkSample(data.data(), L, i));
  }
}

/// One sample of a chunk read in place from the row's blob (no copy, no allocation): the ranking
/// fields decoded, the parameters on demand. Valid only inside the ForEachSampleView callback.
struct SampleView {
  std::int64_t index = 0;
  bool pass = false;
  double min_margin = 0.0;
  const unsigned char* params = nullptr;  ///< np little-endian float64
  const unsigned char* vmargins = nullptr;  ///< nc little-endian float64 (criterion margins)
  const unsigned char* vpasses = nullptr;   ///< nc bytes (criterion verdicts)
  /// Parameter k (k < np).
  double param(std::size_t k) const { return GetF64(params + 8 * k); }
  /// Margin of criterion k (k < nc).
  double criterion_margin(std::size_t k) const { return GetF64(vmargins + 8 * k); }
  /// Verdict of criterion k (k < nc).
  bool criterion_pass(std::size_t k) const { return vpasses[k] != 0; }
};

/// Calls f(const SampleView&) for every stored sample of the stage in chunk order, decoding in
/// place from SQLite's buffer. Throws DbError on a chunk whose size does not match np/nc.
template <typename F>
void ForEachSampleView(Connection& c, std::int64_t stage_id, std::size_t np, std::size_t nc,
                       F&& f) {
  Statement& s = c.Use("SELECT n, data FROM sample_chunks WHERE stage_id = ?1 ORDER BY first_idx, id");
  s.Bind(1, stage_id);
  while (s.Step()) {
    const ChunkLayout L{static_cast<std::size_t>(s.Int(0)), np, nc};
    std::size_t bytes = 0;
    const unsigned char* d = s.Blob(1, &bytes);
    if (bytes != L.total_bytes() || (d == nullptr && L.n > 0))
      throw DbError("results database '" + c.path() + "': corrupt sample chunk of stage " +
                    std::to_string(stage_id));
    SampleView v;
    for (std::size_t i = 0; i < L.n; ++i) {
      v.index = static_cast<std::int64_t>(GetU64(d + 8 * i));
      v.pass = d[L.pass_off() + i] != 0;
      v.min_margin = GetF64(d + L.margin_off() + 8 * i);
      v.params = d + L.params_off() + 8 * i * np;
      v.vmargins = d + L.vmargin_off() + 8 * i * nc;
      v.vpasses = d + L.vpass_off() + i * nc;
      f(static_cast<const SampleView&>(v));
    }
  }
}

}  // namespace clearrig::db
