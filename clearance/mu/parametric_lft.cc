#include "clearance/mu/parametric_lft.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "clearance/lti/freq_response.h"

namespace clearance::mu {

ParametricLft BuildStateFeedbackLft(const PlantMatrices& ab, const std::vector<double>& p0,
                                    const std::vector<int>& index, const std::vector<double>& half_width,
                                    const std::vector<std::string>& names, const Eigen::MatrixXd& k) {
  if (index.size() != half_width.size() || index.size() != names.size() || index.empty()) {
    throw std::invalid_argument("BuildStateFeedbackLft: index, half_width, names must have equal non-zero size");
  }
  auto acl = [&](const std::vector<double>& p) {
    Eigen::MatrixXd a, b;
    ab(p, &a, &b);
    if (b.cols() != k.rows() || k.cols() != a.rows()) throw std::invalid_argument("BuildStateFeedbackLft: K has wrong size");
    return Eigen::MatrixXd(a - b * k);
  };
  ParametricLft l;
  l.a_cl_nominal = acl(p0);
  const int n = static_cast<int>(l.a_cl_nominal.rows());
  std::vector<Eigen::MatrixXd> ls, rs;
  int total = 0;
  for (size_t i = 0; i < index.size(); ++i) {
    if (index[i] < 0 || index[i] >= static_cast<int>(p0.size())) throw std::invalid_argument("BuildStateFeedbackLft: index out of range");
    if (!(half_width[i] > 0)) throw std::invalid_argument("BuildStateFeedbackLft: half_width[" + std::to_string(i) + "] <= 0");
    std::vector<double> pp = p0, pm = p0;
    pp[static_cast<size_t>(index[i])] += half_width[i];
    pm[static_cast<size_t>(index[i])] -= half_width[i];
    const Eigen::MatrixXd ap = acl(pp), am = acl(pm);
    const Eigen::MatrixXd ni = 0.5 * (ap - am);
    const double nn = ni.norm();
    l.affinity_error.push_back(nn > 0 ? (ap - l.a_cl_nominal - ni).norm() / nn : 0.0);
    l.directions.push_back(ni);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(ni, Eigen::ComputeFullU | Eigen::ComputeFullV);
    int r = 0;
    for (int j = 0; j < n; ++j)
      if (svd.singularValues()(j) > 1e-10 * std::max(svd.singularValues()(0), 1e-300)) ++r;
    r = std::max(r, 1);
    ls.push_back(svd.matrixU().leftCols(r) * svd.singularValues().head(r).asDiagonal());
    rs.push_back(svd.matrixV().leftCols(r).transpose());
    l.structure.blocks.push_back({BlockKind::kRealScalar, r, names[i]});
    total += r;
  }
  l.m.a = l.a_cl_nominal;
  l.m.b = Eigen::MatrixXd(n, total);
  l.m.c = Eigen::MatrixXd(total, n);
  l.m.d = Eigen::MatrixXd::Zero(total, total);
  int o = 0;
  for (size_t i = 0; i < ls.size(); ++i) {
    const int r = static_cast<int>(ls[i].cols());
    l.m.b.middleCols(o, r) = ls[i];
    l.m.c.middleRows(o, r) = rs[i];
    o += r;
  }
  l.m.Validate();
  l.names = names;
  l.index = index;
  l.half_width = half_width;
  for (int i : index) l.nominal.push_back(p0[static_cast<size_t>(i)]);
  return l;
}

Eigen::MatrixXd ClosedLoopAt(const ParametricLft& lft, const std::vector<double>& delta) {
  Eigen::MatrixXd a = lft.a_cl_nominal;
  for (size_t i = 0; i < delta.size() && i < lft.directions.size(); ++i) a += delta[i] * lft.directions[i];
  return a;
}

namespace {
std::vector<double> PerParameter(const ParametricLft& lft, const Eigen::MatrixXcd& delta) {
  std::vector<double> out;
  const auto off = lft.structure.Offsets();
  for (size_t i = 0; i < lft.structure.blocks.size(); ++i)
    out.push_back(delta.size() ? delta(off[i], off[i]).real() : 0.0);
  return out;
}
}  // namespace

ParametricMuReport AnalyseParametricLft(const ParametricLft& lft, const SweepOptions& opt, double eps) {
  const FrequencyResponder fr(lft.m);
  auto m = [&](double w) { return fr.EvalJw(w); };
  ParametricMuReport r;
  r.names = lft.names;
  SweepOptions po = opt;
  po.peak_only = true;  // the report keeps only the peak
  const MuSweepResult sw = MuSweep(m, lft.structure, po);
  r.mu_upper = sw.peak.value;
  r.peak_w_rad_s = sw.peak.w_rad_s;
  r.mu_lower = sw.at_peak.lower;
  // Sup over the band: FTD bound at the sweep's scalings + Weyl/resolvent term (band_certificate.h).
  BandCertificateOptions co;
  co.mu = po.mu;
  const BandCertificate cert = CertifyMuOnBand(lft.m, lft.structure, sw, co);
  r.mu_upper_certified = cert.value;
  r.certificate_splits = cert.splits;
  r.certificate_reoptimised = cert.reoptimised;
  // The guaranteed box scaling rests on the certified peak (a grid peak may sit below mu
  // between grid points); 0 when nothing is certified.
  r.stability_margin = r.mu_upper_certified > 0 && std::isfinite(r.mu_upper_certified) ? 1.0 / r.mu_upper_certified : 0.0;
  r.worst_delta = PerParameter(lft, sw.at_peak.lower_detail.worst_delta);
  r.sensitivity = MuSensitivities(m, lft.structure, eps, opt);
  return r;
}

SkewedMuReport SkewedParametricLft(const ParametricLft& lft, const std::vector<std::string>& free_names,
                                   const SweepOptions& opt) {
  std::vector<bool> free(lft.names.size(), false);
  for (const auto& f : free_names) {
    const auto it = std::find(lft.names.begin(), lft.names.end(), f);
    if (it == lft.names.end()) throw std::invalid_argument("SkewedParametricLft: unknown parameter '" + f + "'");
    free[static_cast<size_t>(it - lft.names.begin())] = true;
  }
  SkewedMuReport r;
  for (size_t i = 0; i < free.size(); ++i) (free[i] ? r.free : r.fixed).push_back(lft.names[i]);
  if (r.free.empty()) throw std::invalid_argument("SkewedParametricLft: no free parameter");
  const FrequencyResponder fr(lft.m);
  const std::vector<double> grid = LogGrid(opt);
  std::vector<double> nu;
  auto f = [&](double w) {
    const double v = SkewedMu(fr.EvalJw(w), lft.structure, free, opt.mu, false, 30).upper;
    return std::isfinite(v) ? v : 1e300;
  };
  for (double w : grid) nu.push_back(f(w));
  const Peak pk = RefinePeak(f, grid, nu, opt.max_peaks, opt.refine_iterations);
  r.nu_upper = pk.value;
  r.w_rad_s = pk.w_rad_s;
  r.allowable_scaling = r.nu_upper > 0 ? 1.0 / r.nu_upper : 0.0;
  if (opt.lower_at_peak) {
    const SkewedMuResult s = SkewedMu(fr.EvalJw(pk.w_rad_s), lft.structure, free, opt.mu, true, 40);
    r.nu_lower = std::min(s.lower, r.nu_upper);
    r.destabilising_scaling = s.lower > 0 ? 1.0 / s.lower : 0.0;
    r.worst_delta = PerParameter(lft, s.worst_delta);
  }
  return r;
}

}  // namespace clearance::mu
