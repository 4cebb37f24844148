#include "clearance/models/tabulated_model.h"

#include <cmath>
#include <stdexcept>

namespace clearance::models {

TabulatedModel::TabulatedModel(TabulatedModelConfig config) : config_(std::move(config)) {
  const std::string who = "model '" + config_.name + "'";
  const int n = static_cast<int>(config_.state_names.size());
  const int m = static_cast<int>(config_.input_names.size());
  if (n == 0 || m == 0) throw std::invalid_argument(who + ": state_names and input_names must not be empty");
  if (config_.points.empty()) throw std::invalid_argument(who + ": points: at least one operating point is needed");
  if (config_.schedule_parameter.empty()) throw std::invalid_argument(who + ": schedule_parameter is empty");
  bool identity_c = config_.points.front().c.size() == 0;
  if (identity_c) {
    if (!config_.output_names.empty() && config_.output_names != config_.state_names) {
      throw std::invalid_argument(who + ": output_names given without c");
    }
    config_.output_names = config_.state_names;
  }
  const int p = static_cast<int>(config_.output_names.size());
  for (std::size_t k = 0; k < config_.points.size(); ++k) {
    TabulatedPoint& pt = config_.points[k];
    const std::string where = who + ": point '" + pt.name + "'";
    if (!std::isfinite(pt.schedule)) throw std::invalid_argument(where + ": schedule is not finite");
    if (k > 0 && !(pt.schedule > config_.points[k - 1].schedule)) throw std::invalid_argument(where + ": schedule values must be strictly increasing");
    if (identity_c != (pt.c.size() == 0)) throw std::invalid_argument(where + ": c must be given for every point or for none");
    if (identity_c) pt.c = Eigen::MatrixXd::Identity(n, n);
    if (pt.d.size() == 0) pt.d = Eigen::MatrixXd::Zero(p, m);
    const auto dims = [&](const Eigen::MatrixXd& x, int r, int c, const char* what) {
      if (x.rows() != r || x.cols() != c) {
        throw std::invalid_argument(where + ": " + what + " must be " + std::to_string(r) + " x " + std::to_string(c) +
                                    ", got " + std::to_string(x.rows()) + " x " + std::to_string(x.cols()));
      }
      if (!x.allFinite()) throw std::invalid_argument(where + ": " + what + " has non-finite entries");
    };
    dims(pt.a, n, n, "a");
    dims(pt.b, n, m, "b");
    dims(pt.c, p, n, "c");
    dims(pt.d, p, m, "d");
  }
  ParameterInfo s;
  s.name = config_.schedule_parameter;
  s.unit = config_.schedule_unit;
  s.description = "scheduling parameter of the tabulated model";
  s.nominal = s.mean = config_.points.front().schedule;
  s.lo = s.valid_min = config_.points.front().schedule;
  s.hi = s.valid_max = config_.points.back().schedule;
  s.distribution = config_.points.size() > 1 ? Distribution::kUniform : Distribution::kFixed;
  params_ = {s};
}

StateSpace TabulatedModel::Linearize(const ParamVector& p) const {
  CheckParams(config_.name, params_, p);
  const double x = p[0];
  const auto& pts = config_.points;
  std::size_t i = 1;
  while (i + 1 < pts.size() && pts[i].schedule < x) ++i;
  StateSpace s;
  if (pts.size() == 1) {
    s.a = pts[0].a; s.b = pts[0].b; s.c = pts[0].c; s.d = pts[0].d;
  } else {
    // Piecewise-linear in the schedule; t == 0 or 1 returns the tabulated point exactly.
    const double t = (x - pts[i - 1].schedule) / (pts[i].schedule - pts[i - 1].schedule);
    const TabulatedPoint& p0 = pts[i - 1];
    const TabulatedPoint& p1 = pts[i];
    if (t == 0.0) {
      s.a = p0.a; s.b = p0.b; s.c = p0.c; s.d = p0.d;
    } else if (t == 1.0) {
      s.a = p1.a; s.b = p1.b; s.c = p1.c; s.d = p1.d;
    } else {
      s.a = (1.0 - t) * p0.a + t * p1.a;
      s.b = (1.0 - t) * p0.b + t * p1.b;
      s.c = (1.0 - t) * p0.c + t * p1.c;
      s.d = (1.0 - t) * p0.d + t * p1.d;
    }
  }
  s.state_names = config_.state_names;
  s.input_names = config_.input_names;
  s.output_names = config_.output_names;
  s.Validate();
  return s;
}

std::vector<std::string> TabulatedModel::OperatingPointNames() const {
  std::vector<std::string> out;
  for (const auto& pt : config_.points) out.push_back(pt.name);
  return out;
}

ParamVector TabulatedModel::OperatingPoint(const std::string& point) const {
  for (const auto& pt : config_.points) {
    if (pt.name == point) return ParamVector::Constant(1, pt.schedule);
  }
  throw std::invalid_argument("model '" + config_.name + "': unknown operating point '" + point + "'");
}

}  // namespace clearance::models
