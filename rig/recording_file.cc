#include "rig/recording_file.h"

#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "rig/convert.h"

namespace clearrig::rig {
namespace {

constexpr uint32_t kMagic = 0x43524543;  // "CREC"
constexpr uint32_t kVersion = 1;

template <class T>
void Put(std::ofstream& f, const T& v) { f.write(reinterpret_cast<const char*>(&v), sizeof(T)); }
template <class T>
void Get(std::ifstream& f, T& v) {
  f.read(reinterpret_cast<char*>(&v), sizeof(T));
  if (!f) throw std::runtime_error("recording: truncated file");
}
template <class T>
void PutVec(std::ofstream& f, const std::vector<T>& v) {
  Put(f, static_cast<uint64_t>(v.size()));
  if (!v.empty()) f.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}
template <class T>
void GetVec(std::ifstream& f, std::vector<T>& v) {
  uint64_t n = 0;
  Get(f, n);
  if (n > (1ULL << 28)) throw std::runtime_error("recording: bad count");
  v.resize(n);
  if (n > 0) {
    f.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
    if (!f) throw std::runtime_error("recording: truncated file");
  }
}

}  // namespace

void SaveRecording(const Recording& rec, const std::string& path) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("recording: cannot write '" + path + "'");
  Put(f, kMagic);
  Put(f, kVersion);
  const idl::PlantConfig cfg = ToIdl(rec.config);
  Put(f, cfg);  // plain IDL type: fixed layout
  PutVec(f, rec.sensors);
  PutVec(f, rec.actuators);
  PutVec(f, rec.pilots);
  Put(f, static_cast<uint32_t>(rec.outcome));
  PutVec(f, std::vector<char>(rec.message.begin(), rec.message.end()));
  if (!f) throw std::runtime_error("recording: write to '" + path + "' failed");
}

Recording LoadRecording(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("recording: cannot read '" + path + "'");
  uint32_t magic = 0, version = 0;
  Get(f, magic);
  Get(f, version);
  if (magic != kMagic || version != kVersion) throw std::runtime_error("recording: '" + path + "' is not a v1 recording");
  idl::PlantConfig cfg;
  Get(f, cfg);
  Recording rec;
  rec.config = FromIdl(cfg);
  GetVec(f, rec.sensors);
  GetVec(f, rec.actuators);
  GetVec(f, rec.pilots);
  uint32_t outcome = 0;
  Get(f, outcome);
  if (outcome > 2) throw std::runtime_error("recording: bad outcome");
  rec.outcome = static_cast<RunOutcome>(outcome);
  std::vector<char> msg;
  GetVec(f, msg);
  rec.message.assign(msg.begin(), msg.end());
  return rec;
}

}  // namespace clearrig::rig
