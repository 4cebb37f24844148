#pragma once
// The resume key of a campaign: a hash of its text.

#include <cstdint>
#include <string>

namespace clearance {

/// 64-bit FNV-1a of the campaign text as 16 lower-case hex digits: the resume key
/// (identical text, seed included, gives the identical hash).
inline std::string HashCampaignText(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  static const char kHex[] = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i) {
    out[static_cast<std::size_t>(i)] = kHex[h & 0xfu];
    h >>= 4;
  }
  return out;
}

}  // namespace clearance
