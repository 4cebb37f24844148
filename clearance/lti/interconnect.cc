#include "clearance/lti/interconnect.h"

#include <algorithm>
#include <stdexcept>

namespace clearance {
namespace {

using Eigen::MatrixXd;

std::vector<std::string> NamesOr(const std::vector<std::string>& names, int count, const char* prefix) {
  if (static_cast<int>(names.size()) == count) return names;
  std::vector<std::string> out;
  out.reserve(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) out.push_back(prefix + std::to_string(i));
  return out;
}

std::vector<std::string> Concat(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  std::vector<std::string> out = a;
  out.insert(out.end(), b.begin(), b.end());
  return out;
}

std::vector<std::string> Pick(const std::vector<std::string>& names, const std::vector<int>& idx) {
  std::vector<std::string> out;
  out.reserve(idx.size());
  for (int i : idx) out.push_back(names[static_cast<size_t>(i)]);
  return out;
}

void CheckIndices(const std::vector<int>& idx, int count, const char* what) {
  std::vector<bool> seen(static_cast<size_t>(count), false);
  for (int i : idx) {
    if (i < 0 || i >= count)
      throw std::invalid_argument(std::string("Feedback: ") + what + " index " + std::to_string(i) +
                                  " out of range [0, " + std::to_string(count) + ")");
    if (seen[static_cast<size_t>(i)])
      throw std::invalid_argument(std::string("Feedback: ") + what + " index " + std::to_string(i) +
                                  " repeated");
    seen[static_cast<size_t>(i)] = true;
  }
}

StateSpace Make(MatrixXd a, MatrixXd b, MatrixXd c, MatrixXd d, std::vector<std::string> xs,
                std::vector<std::string> us, std::vector<std::string> ys) {
  StateSpace out;
  out.a = std::move(a);
  out.b = std::move(b);
  out.c = std::move(c);
  out.d = std::move(d);
  out.state_names = std::move(xs);
  out.input_names = std::move(us);
  out.output_names = std::move(ys);
  out.Validate();
  return out;
}

// Closes u[feedin] += sign * v, v = K e, e = y[feedout]; keeps every input and output of g.
// Eliminates the algebraic loop through W v = ..., W = I - sign * Dk * D(feedout, feedin).
StateSpace CloseLoop(const StateSpace& g, const StateSpace& k, const std::vector<int>& feedin,
                     const std::vector<int>& feedout, double sign, const char* who) {
  const int n = g.num_states(), m = g.num_inputs(), p = g.num_outputs();
  const int nk = k.num_states(), mk = k.num_inputs(), pk = k.num_outputs();
  if (pk != static_cast<int>(feedin.size()) || mk != static_cast<int>(feedout.size()))
    throw std::invalid_argument(std::string(who) + ": controller is " + std::to_string(pk) + "x" +
                                std::to_string(mk) + " but " + std::to_string(feedin.size()) +
                                " feedback inputs and " + std::to_string(feedout.size()) +
                                " feedback outputs were chosen");
  CheckIndices(feedin, m, "input");
  CheckIndices(feedout, p, "output");
  const int total = n + nk + m;  // closed-loop "signal" columns: [x; xk; r]

  MatrixXd fc(mk, n), fd(mk, m), d22(mk, pk);
  for (int i = 0; i < mk; ++i) {
    fc.row(i) = g.c.row(feedout[static_cast<size_t>(i)]);
    fd.row(i) = g.d.row(feedout[static_cast<size_t>(i)]);
    for (int j = 0; j < pk; ++j) d22(i, j) = g.d(feedout[static_cast<size_t>(i)], feedin[static_cast<size_t>(j)]);
  }
  // v = Ck xk + Dk (C_f x + D_f r + sign * D22 v)  =>  W v = Dk C_f x + Ck xk + Dk D_f r.
  const MatrixXd w = MatrixXd::Identity(pk, pk) - sign * k.d * d22;
  if (pk > 0) {
    Eigen::JacobiSVD<MatrixXd> svd(w);
    const auto& sv = svd.singularValues();
    if (sv(sv.size() - 1) <= 1e-12 * std::max(1.0, sv(0)))
      throw std::domain_error(std::string(who) + ": interconnection is not well posed (I - D22*Dk singular)");
  }
  MatrixXd rhs = MatrixXd::Zero(pk, total);
  rhs.leftCols(n) = k.d * fc;
  rhs.middleCols(n, nk) = k.c;
  rhs.rightCols(m) = k.d * fd;
  const MatrixXd v = pk > 0 ? MatrixXd(w.fullPivLu().solve(rhs)) : MatrixXd(0, total);

  MatrixXd u = MatrixXd::Zero(m, total);
  u.rightCols(m).setIdentity();
  for (int j = 0; j < pk; ++j) u.row(feedin[static_cast<size_t>(j)]) += sign * v.row(j);
  MatrixXd y = g.d * u;
  y.leftCols(n) += g.c;
  MatrixXd e(mk, total);
  for (int i = 0; i < mk; ++i) e.row(i) = y.row(feedout[static_cast<size_t>(i)]);

  MatrixXd dx = g.b * u;
  dx.leftCols(n) += g.a;
  MatrixXd dxk = k.b * e;
  dxk.middleCols(n, nk) += k.a;

  MatrixXd a(n + nk, n + nk), b(n + nk, m);
  a.topRows(n) = dx.leftCols(n + nk);
  a.bottomRows(nk) = dxk.leftCols(n + nk);
  b.topRows(n) = dx.rightCols(m);
  b.bottomRows(nk) = dxk.rightCols(m);
  return Make(std::move(a), std::move(b), y.leftCols(n + nk), y.rightCols(m),
              Concat(NamesOr(g.state_names, n, "x"), NamesOr(k.state_names, nk, "xk")),
              NamesOr(g.input_names, m, "u"), NamesOr(g.output_names, p, "y"));
}

std::vector<int> Range(int begin, int end) {
  std::vector<int> out;
  for (int i = begin; i < end; ++i) out.push_back(i);
  return out;
}

}  // namespace

StateSpace StaticGain(const Eigen::MatrixXd& d, std::vector<std::string> input_names,
                      std::vector<std::string> output_names) {
  return Make(MatrixXd(0, 0), MatrixXd(0, d.cols()), MatrixXd(d.rows(), 0), d, {},
              std::move(input_names), std::move(output_names));
}

StateSpace Series(const StateSpace& g1, const StateSpace& g2) {
  if (g1.num_outputs() != g2.num_inputs())
    throw std::invalid_argument("Series: g1 has " + std::to_string(g1.num_outputs()) +
                                " outputs but g2 has " + std::to_string(g2.num_inputs()) + " inputs");
  const int n1 = g1.num_states(), n2 = g2.num_states();
  MatrixXd a = MatrixXd::Zero(n1 + n2, n1 + n2);
  a.topLeftCorner(n1, n1) = g1.a;
  a.bottomLeftCorner(n2, n1) = g2.b * g1.c;
  a.bottomRightCorner(n2, n2) = g2.a;
  MatrixXd b(n1 + n2, g1.num_inputs());
  b.topRows(n1) = g1.b;
  b.bottomRows(n2) = g2.b * g1.d;
  MatrixXd c(g2.num_outputs(), n1 + n2);
  c.leftCols(n1) = g2.d * g1.c;
  c.rightCols(n2) = g2.c;
  return Make(std::move(a), std::move(b), std::move(c), g2.d * g1.d,
              Concat(NamesOr(g1.state_names, n1, "x"), NamesOr(g2.state_names, n2, "x2_")),
              NamesOr(g1.input_names, g1.num_inputs(), "u"),
              NamesOr(g2.output_names, g2.num_outputs(), "y"));
}

StateSpace Parallel(const StateSpace& g1, const StateSpace& g2, int sign) {
  if (sign != 1 && sign != -1) throw std::invalid_argument("Parallel: sign must be +1 or -1");
  if (g1.num_inputs() != g2.num_inputs() || g1.num_outputs() != g2.num_outputs())
    throw std::invalid_argument("Parallel: g1 and g2 must have the same numbers of inputs and outputs");
  const int n1 = g1.num_states(), n2 = g2.num_states();
  const double s = static_cast<double>(sign);
  MatrixXd a = MatrixXd::Zero(n1 + n2, n1 + n2);
  a.topLeftCorner(n1, n1) = g1.a;
  a.bottomRightCorner(n2, n2) = g2.a;
  MatrixXd b(n1 + n2, g1.num_inputs());
  b.topRows(n1) = g1.b;
  b.bottomRows(n2) = g2.b;
  MatrixXd c(g1.num_outputs(), n1 + n2);
  c.leftCols(n1) = g1.c;
  c.rightCols(n2) = s * g2.c;
  return Make(std::move(a), std::move(b), std::move(c), g1.d + s * g2.d,
              Concat(NamesOr(g1.state_names, n1, "x"), NamesOr(g2.state_names, n2, "x2_")),
              NamesOr(g1.input_names, g1.num_inputs(), "u"),
              NamesOr(g1.output_names, g1.num_outputs(), "y"));
}

StateSpace Append(const StateSpace& g1, const StateSpace& g2) {
  const int n1 = g1.num_states(), n2 = g2.num_states();
  const int m1 = g1.num_inputs(), m2 = g2.num_inputs();
  const int p1 = g1.num_outputs(), p2 = g2.num_outputs();
  MatrixXd a = MatrixXd::Zero(n1 + n2, n1 + n2), b = MatrixXd::Zero(n1 + n2, m1 + m2);
  MatrixXd c = MatrixXd::Zero(p1 + p2, n1 + n2), d = MatrixXd::Zero(p1 + p2, m1 + m2);
  a.topLeftCorner(n1, n1) = g1.a;
  a.bottomRightCorner(n2, n2) = g2.a;
  b.topLeftCorner(n1, m1) = g1.b;
  b.bottomRightCorner(n2, m2) = g2.b;
  c.topLeftCorner(p1, n1) = g1.c;
  c.bottomRightCorner(p2, n2) = g2.c;
  d.topLeftCorner(p1, m1) = g1.d;
  d.bottomRightCorner(p2, m2) = g2.d;
  return Make(std::move(a), std::move(b), std::move(c), std::move(d),
              Concat(NamesOr(g1.state_names, n1, "x"), NamesOr(g2.state_names, n2, "x2_")),
              Concat(NamesOr(g1.input_names, m1, "u"), NamesOr(g2.input_names, m2, "u2_")),
              Concat(NamesOr(g1.output_names, p1, "y"), NamesOr(g2.output_names, p2, "y2_")));
}

StateSpace Append(const std::vector<StateSpace>& systems) {
  if (systems.empty()) return StaticGain(MatrixXd(0, 0));
  StateSpace out = systems.front();
  out.Validate();
  for (size_t i = 1; i < systems.size(); ++i) out = Append(out, systems[i]);
  return out;
}

StateSpace Feedback(const StateSpace& g, const StateSpace& k, FeedbackSign sign) {
  return CloseLoop(g, k, Range(0, g.num_inputs()), Range(0, g.num_outputs()),
                   static_cast<double>(static_cast<int>(sign)), "Feedback");
}

StateSpace Feedback(const StateSpace& g, const StateSpace& k, const std::vector<int>& feedin,
                    const std::vector<int>& feedout, FeedbackSign sign) {
  return CloseLoop(g, k, feedin, feedout, static_cast<double>(static_cast<int>(sign)), "Feedback");
}

StateSpace Feedback(const StateSpace& g, const StateSpace& k, const std::vector<std::string>& feedin,
                    const std::vector<std::string>& feedout, FeedbackSign sign) {
  std::vector<int> in, out;
  for (const auto& name : feedin) in.push_back(g.InputIndex(name));
  for (const auto& name : feedout) out.push_back(g.OutputIndex(name));
  return Feedback(g, k, in, out, sign);
}

StateSpace LowerLft(const StateSpace& p, const StateSpace& k) {
  const int nu = k.num_outputs(), ny = k.num_inputs();
  if (nu > p.num_inputs() || ny > p.num_outputs())
    throw std::invalid_argument("LowerLft: K is " + std::to_string(nu) + "x" + std::to_string(ny) +
                                " but P has only " + std::to_string(p.num_outputs()) + " outputs and " +
                                std::to_string(p.num_inputs()) + " inputs");
  const int nw = p.num_inputs() - nu, nz = p.num_outputs() - ny;
  StateSpace cl = CloseLoop(p, k, Range(nw, nw + nu), Range(nz, nz + ny), 1.0, "LowerLft");
  return SelectChannels(cl, Range(0, nw), Range(0, nz));
}

StateSpace UpperLft(const StateSpace& m, const StateSpace& delta) {
  const int nwd = delta.num_outputs(), nzd = delta.num_inputs();
  if (nwd > m.num_inputs() || nzd > m.num_outputs())
    throw std::invalid_argument("UpperLft: Delta is " + std::to_string(nwd) + "x" + std::to_string(nzd) +
                                " but M has only " + std::to_string(m.num_outputs()) + " outputs and " +
                                std::to_string(m.num_inputs()) + " inputs");
  StateSpace cl = CloseLoop(m, delta, Range(0, nwd), Range(0, nzd), 1.0, "UpperLft");
  return SelectChannels(cl, Range(nwd, m.num_inputs()), Range(nzd, m.num_outputs()));
}

StateSpace SelectChannels(const StateSpace& g, const std::vector<int>& inputs,
                          const std::vector<int>& outputs) {
  const int n = g.num_states();
  MatrixXd b(n, static_cast<int>(inputs.size())), c(static_cast<int>(outputs.size()), n);
  MatrixXd d(static_cast<int>(outputs.size()), static_cast<int>(inputs.size()));
  for (size_t j = 0; j < inputs.size(); ++j) {
    if (inputs[j] < 0 || inputs[j] >= g.num_inputs())
      throw std::invalid_argument("SelectChannels: input index " + std::to_string(inputs[j]) + " out of range");
    b.col(static_cast<int>(j)) = g.b.col(inputs[j]);
  }
  for (size_t i = 0; i < outputs.size(); ++i) {
    if (outputs[i] < 0 || outputs[i] >= g.num_outputs())
      throw std::invalid_argument("SelectChannels: output index " + std::to_string(outputs[i]) + " out of range");
    c.row(static_cast<int>(i)) = g.c.row(outputs[i]);
    for (size_t j = 0; j < inputs.size(); ++j)
      d(static_cast<int>(i), static_cast<int>(j)) = g.d(outputs[i], inputs[j]);
  }
  return Make(g.a, std::move(b), std::move(c), std::move(d), NamesOr(g.state_names, n, "x"),
              Pick(NamesOr(g.input_names, g.num_inputs(), "u"), inputs),
              Pick(NamesOr(g.output_names, g.num_outputs(), "y"), outputs));
}

}  // namespace clearance
