#include "clearance/geometry/map_slice.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace clearance::geometry {

MapSlice ResolveMapSlice(const std::vector<std::string>& names, const std::vector<double>& nominal,
                         const std::string& x, const std::string& y,
                         const std::map<std::string, double>& at) {
  auto find = [&](const std::string& n, const char* what) {
    auto it = std::find(names.begin(), names.end(), n);
    if (it == names.end()) {
      std::string known;
      for (const auto& k : names) known += (known.empty() ? "" : ", ") + k;
      throw std::invalid_argument(std::string(what) + ": unknown parameter '" + n +
                                  "' (stage parameters: " + (known.empty() ? "none" : known) +
                                  ")");
    }
    return static_cast<std::size_t>(it - names.begin());
  };
  MapSlice s;
  s.x = find(x, "x");
  s.y = find(y, "y");
  if (s.x == s.y)
    throw std::invalid_argument("x and y must be different parameters, both are '" + x + "'");
  s.at.assign(names.size(), std::numeric_limits<double>::quiet_NaN());
  for (const auto& kv : at) {
    const std::size_t k = find(kv.first, "at");
    if (k == s.x || k == s.y)
      throw std::invalid_argument("at: '" + kv.first +
                                  "' is a map axis and cannot also be a slice value");
    if (!std::isfinite(kv.second))
      throw std::invalid_argument("at: value of '" + kv.first + "' is not finite");
    s.at[k] = kv.second;
  }
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (k == s.x || k == s.y) continue;
    s.others.push_back(k);
    if (std::isnan(s.at[k])) {
      s.at[k] = k < nominal.size() ? nominal[k] : std::numeric_limits<double>::quiet_NaN();
      if (!std::isfinite(s.at[k]))
        throw std::invalid_argument("at: parameter '" + names[k] +
                                    "' has no stored nominal; give at=" + names[k] + ":VALUE");
    }
  }
  return s;
}

std::vector<std::pair<double, double>> CellBounds(const std::vector<double>& sorted, double lo,
                                                  double hi) {
  const std::size_t n = sorted.size();
  std::vector<std::pair<double, double>> b(n);
  if (n == 1) {
    b[0] = {std::isfinite(lo) ? lo : sorted[0], std::isfinite(hi) ? hi : sorted[0]};
    return b;
  }
  for (std::size_t k = 0; k < n; ++k) {
    const double left = k > 0 ? 0.5 * (sorted[k - 1] + sorted[k])
                              : sorted[0] - 0.5 * (sorted[1] - sorted[0]);
    const double right = k + 1 < n ? 0.5 * (sorted[k] + sorted[k + 1])
                                   : sorted[n - 1] + 0.5 * (sorted[n - 1] - sorted[n - 2]);
    b[k] = {left, right};
  }
  return b;
}

double NearestValue(const std::set<double>& values, double v) {
  double best = v, dist = std::numeric_limits<double>::infinity();
  for (double w : values)
    if (std::abs(w - v) < dist) dist = std::abs(w - v), best = w;
  return best;
}

}  // namespace clearance::geometry
