#pragma once
// Blob encodings of the records (internal to db/), all little-endian IEEE-754 float64 / int64:
// - per-record vectors: parameters are n float64; per-criterion verdicts are n float64 margins
//   followed by n pass bytes (0 or 1);
// - a sample chunk (one row of sample_chunks holding n samples of a stage with np parameters
//   and nc criteria) is columnar, so the ranking prefix can be read alone:
//     idx int64[n] | pass u8[n] | min_margin f64[n] | params f64[n][np] |
//     verdict margins f64[n][nc] | verdict pass u8[n][nc]

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "clearance/results/records.h"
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

/// Byte offsets of the columns of a sample chunk.
struct ChunkLayout {
  std::size_t n = 0;   ///< samples in the chunk
  std::size_t np = 0;  ///< parameters per sample
  std::size_t nc = 0;  ///< criteria per sample
  std::size_t pass_off() const { return 8 * n; }
  std::size_t margin_off() const { return 9 * n; }
  std::size_t prefix_bytes() const { return 17 * n; }  ///< idx + pass + min_margin
  std::size_t params_off() const { return 17 * n; }
  std::size_t vmargin_off() const { return params_off() + 8 * n * np; }
  std::size_t vpass_off() const { return vmargin_off() + 8 * n * nc; }
  std::size_t total_bytes() const { return vpass_off() + n * nc; }
};

/// The ranking fields of one sample of a chunk.
struct ChunkKey {
  std::int64_t index = 0;
  bool pass = false;
  double min_margin = 0.0;
};

inline void PutU64(unsigned char* p, std::uint64_t v) {
  for (int b = 0; b < 8; ++b) p[b] = static_cast<unsigned char>(v >> (8 * b));
}
inline std::uint64_t GetU64(const unsigned char* p) {
  std::uint64_t v = 0;
  for (int b = 7; b >= 0; --b) v = (v << 8) | p[b];
  return v;
}
inline void PutF64(unsigned char* p, double d) {
  std::uint64_t v;
  std::memcpy(&v, &d, 8);
  PutU64(p, v);
}
inline double GetF64(const unsigned char* p) {
  const std::uint64_t v = GetU64(p);
  double d;
  std::memcpy(&d, &v, 8);
  return d;
}

/// Encodes samples (all with np params and nc verdicts) as one chunk into out (replaced).
inline void EncodeChunk(const std::vector<const clearance::SampleRecord*>& samples, std::size_t np,
                        std::size_t nc, std::vector<unsigned char>& out) {
  const ChunkLayout L{samples.size(), np, nc};
  out.assign(L.total_bytes(), 0);
  unsigned char* d = out.data();
  for (std::size_t i = 0; i < L.n; ++i) {
    const auto& s = *samples[i];
    PutU64(d + 8 * i, static_cast<std::uint64_t>(s.index));
    d[L.pass_off() + i] = s.pass ? 1 : 0;
    PutF64(d + L.margin_off() + 8 * i, s.min_margin);
    for (std::size_t k = 0; k < np; ++k) PutF64(d + L.params_off() + 8 * (i * np + k), s.params[k]);
    for (std::size_t k = 0; k < nc; ++k) {
      PutF64(d + L.vmargin_off() + 8 * (i * nc + k), s.verdicts[k].margin);
      d[L.vpass_off() + i * nc + k] = s.verdicts[k].pass ? 1 : 0;
    }
  }
}

/// Decodes the ranking prefix (prefix_bytes() bytes) of a chunk of n samples.
inline std::vector<ChunkKey> DecodeChunkPrefix(const unsigned char* prefix, std::size_t n) {
  std::vector<ChunkKey> keys(n);
  for (std::size_t i = 0; i < n; ++i) {
    keys[i].index = static_cast<std::int64_t>(GetU64(prefix + 8 * i));
    keys[i].pass = prefix[8 * n + i] != 0;
    keys[i].min_margin = GetF64(prefix + 9 * n + 8 * i);
  }
  return keys;
}

/// Decodes sample `pos` of a whole chunk blob.
inline clearance::SampleRecord DecodeChunkSample(const unsigned char* d, const ChunkLayout& L,
                                                 std::size_t pos) {
  clearance::SampleRecord s;
  s.index = static_cast<std::int64_t>(GetU64(d + 8 * pos));
  s.pass = d[L.pass_off() + pos] != 0;
  s.min_margin = GetF64(d + L.margin_off() + 8 * pos);
  s.params.resize(L.np);
  for (std::size_t k = 0; k < L.np; ++k) s.params[k] = GetF64(d + L.params_off() + 8 * (pos * L.np + k));
  s.verdicts.resize(L.nc);
  for (std::size_t k = 0; k < L.nc; ++k) {
    s.verdicts[k].margin = GetF64(d + L.vmargin_off() + 8 * (pos * L.nc + k));
    s.verdicts[k].pass = d[L.vpass_off() + pos * L.nc + k] != 0;
  }
  return s;
}

/// Reads sample `pos` of the chunk open in `blob` (three small reads), its key already known.
inline clearance::SampleRecord ReadChunkSample(BlobReader& blob, const ChunkLayout& L,
                                               std::size_t pos, const ChunkKey& key) {
  clearance::SampleRecord s;
  s.index = key.index;
  s.pass = key.pass;
  s.min_margin = key.min_margin;
  std::vector<unsigned char> buf(8 * L.np);
  blob.Read(buf.data(), buf.size(), L.params_off() + 8 * pos * L.np);
  s.params.resize(L.np);
  for (std::size_t k = 0; k < L.np; ++k) s.params[k] = GetF64(buf.data() + 8 * k);
  buf.resize(9 * L.nc);
  blob.Read(buf.data(), 8 * L.nc, L.vmargin_off() + 8 * pos * L.nc);
  blob.Read(buf.data() + 8 * L.nc, L.nc, L.vpass_off() + pos * L.nc);
  s.verdicts.resize(L.nc);
  for (std::size_t k = 0; k < L.nc; ++k) {
    s.verdicts[k].margin = GetF64(buf.data() + 8 * k);
    s.verdicts[k].pass = buf[8 * L.nc + k] != 0;
  }
  return s;
}

}  // namespace clearrig::db
