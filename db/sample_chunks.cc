#include "db/sample_chunks.h"

#include <algorithm>
#include <cmath>

namespace clearrig::db {

namespace {

struct ChunkRef {
  std::int64_t rowid;
  ChunkLayout layout;
};

std::vector<ChunkRef> Chunks(Connection& c, std::int64_t stage_id, std::size_t np,
                             std::size_t nc) {
  Statement& s = c.Use("SELECT id, n FROM sample_chunks WHERE stage_id = ?1 ORDER BY first_idx, id");
  s.Bind(1, stage_id);
  std::vector<ChunkRef> out;
  while (s.Step()) out.push_back({s.Int(0), {static_cast<std::size_t>(s.Int(1)), np, nc}});
  return out;
}

// Calls f(key, chunk number, position) for every sample, reading only chunk prefixes.
template <typename F>
void ScanKeys(Connection& c, const std::vector<ChunkRef>& chunks, F&& f) {
  BlobReader blob(c, "sample_chunks", "data");
  std::vector<unsigned char> prefix;
  for (std::size_t ci = 0; ci < chunks.size(); ++ci) {
    const ChunkLayout& L = chunks[ci].layout;
    if (blob.Open(chunks[ci].rowid) != L.total_bytes())
      throw DbError("results database '" + c.path() + "': corrupt sample chunk " +
                    std::to_string(chunks[ci].rowid));
    prefix.resize(L.prefix_bytes());
    blob.Read(prefix.data(), prefix.size(), 0);
    const std::vector<ChunkKey> keys = DecodeChunkPrefix(prefix.data(), L.n);
    for (std::size_t i = 0; i < keys.size(); ++i) f(keys[i], ci, i);
  }
}

}  // namespace

std::vector<std::int64_t> StoredSampleIndices(Connection& c, std::int64_t stage_id,
                                              std::size_t np, std::size_t nc) {
  std::vector<std::int64_t> out;
  ScanKeys(c, Chunks(c, stage_id, np, nc),
           [&](const ChunkKey& k, std::size_t, std::size_t) { out.push_back(k.index); });
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<clearance::SampleRecord> RankedSamples(Connection& c, std::int64_t stage_id,
                                                   std::size_t np, std::size_t nc,
                                                   PassFilter filter, std::int64_t limit,
                                                   std::int64_t offset, std::int64_t* total) {
  struct Ranked {
    ChunkKey key;
    std::size_t chunk, pos;
  };
  const auto chunks = Chunks(c, stage_id, np, nc);
  std::vector<Ranked> all;
  ScanKeys(c, chunks, [&](const ChunkKey& k, std::size_t ci, std::size_t pos) {
    if (filter == PassFilter::kFailing && k.pass) return;
    if (filter == PassFilter::kPassing && !k.pass) return;
    all.push_back({k, ci, pos});
  });
  if (total) *total = static_cast<std::int64_t>(all.size());
  auto less = [](const Ranked& a, const Ranked& b) {
    const bool an = std::isnan(a.key.min_margin), bn = std::isnan(b.key.min_margin);
    if (an != bn) return an;  // unknown margins rank worst
    if (!an && a.key.min_margin != b.key.min_margin) return a.key.min_margin < b.key.min_margin;
    return a.key.index < b.key.index;
  };
  const auto n = static_cast<std::int64_t>(all.size());
  const std::int64_t begin = std::min(std::max<std::int64_t>(offset, 0), n);
  const std::int64_t end = limit < 0 ? n : std::min(n, begin + limit);
  std::vector<clearance::SampleRecord> out;
  if (begin >= end) return out;
  std::partial_sort(all.begin(), all.begin() + end, all.end(), less);
  BlobReader blob(c, "sample_chunks", "data");
  std::size_t open = static_cast<std::size_t>(-1);
  for (std::int64_t i = begin; i < end; ++i) {
    const Ranked& r = all[static_cast<std::size_t>(i)];
    if (r.chunk != open) {
      blob.Open(chunks[r.chunk].rowid);
      open = r.chunk;
    }
    out.push_back(ReadChunkSample(blob, chunks[r.chunk].layout, r.pos, r.key));
  }
  return out;
}

}  // namespace clearrig::db
