// bench_poly: the polynomial method (seed 001) against a 65 x 65 grid on the analytic families,
// both scored against a 513 x 513 closed-form ground truth (misclassified area fraction).
// Usage: bench_poly [google-benchmark flags] [--summary] [--ascii=FAMILY]
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

#include <benchmark/benchmark.h>

#include "clearance/lti/charpoly.h"
#include "clearance/models/model_registry.h"
#include "clearance/models/scas.h"
#include "clearance/poly/polynomial_method.h"
#include "clearance/poly/polynomial_roots.h"
#include "tests/unit/poly/analytic_families.h"

namespace {

using clearance::BoxLabel;
using clearance::poly::PolynomialResult;
using clearance::poly::testing::AnalyticFamily;

constexpr int kTruth = 513;
constexpr int kGrid = 65;

Eigen::VectorXd At(const AnalyticFamily& f, double u, double v) {
  const Eigen::VectorXd lower = f.space.BoxLower();
  return lower + Eigen::Vector2d(u, v).cwiseProduct(f.space.BoxUpper() - lower);
}

std::vector<char> Truth(const AnalyticFamily& f) {
  std::vector<char> t(kTruth * kTruth);
  for (int i = 0; i < kTruth; ++i) {
    for (int j = 0; j < kTruth; ++j) {
      t[static_cast<size_t>(i * kTruth + j)] = f.truth(At(f, i / 512.0, j / 512.0)) ? 1 : 0;
    }
  }
  return t;
}

// The grid method: one model evaluation and one root check per node.
std::vector<char> GridVerdicts(const AnalyticFamily& f, int* evaluations) {
  std::vector<char> g(kGrid * kGrid);
  *evaluations = 0;
  for (int i = 0; i < kGrid; ++i) {
    for (int j = 0; j < kGrid; ++j) {
      const Eigen::VectorXd c = f.coefficients(At(f, i / 64.0, j / 64.0));
      ++*evaluations;
      g[static_cast<size_t>(i * kGrid + j)] =
          f.region.ContainsAll(clearance::poly::PolynomialRoots(c)) ? 1 : 0;
    }
  }
  return g;
}

struct Score {
  double misclassified = 0.0;  // area fraction
  double undetermined = 0.0;   // area fraction (scored by the centre margin)
};

Score ScoreGrid(const std::vector<char>& truth, const std::vector<char>& grid) {
  Score s;
  for (int i = 0; i < kTruth; ++i) {
    for (int j = 0; j < kTruth; ++j) {
      const int gi = (i + 4) / 8, gj = (j + 4) / 8;  // nearest node (ties to the upper node)
      if (grid[static_cast<size_t>(gi * kGrid + gj)] != truth[static_cast<size_t>(i * kTruth + j)]) {
        s.misclassified += 1.0;
      }
    }
  }
  s.misclassified /= kTruth * kTruth;
  return s;
}

// Rasterises the boxes: 1 cleared, 0 not cleared, 2/3 undetermined with negative/positive margin.
std::vector<char> Raster(const AnalyticFamily& f, const PolynomialResult& r) {
  std::vector<char> out(kTruth * kTruth, 0);
  const Eigen::VectorXd lower = f.space.BoxLower();
  const Eigen::VectorXd range = f.space.BoxUpper() - lower;
  for (const auto& b : r.boxes) {
    const Eigen::VectorXd lo = (b.lower - lower).cwiseQuotient(range) * 512.0;
    const Eigen::VectorXd hi = (b.upper - lower).cwiseQuotient(range) * 512.0;
    const int i0 = static_cast<int>(std::ceil(lo[0] - 1e-9)), j0 = static_cast<int>(std::ceil(lo[1] - 1e-9));
    int i1 = static_cast<int>(std::ceil(hi[0] - 1e-9)) - 1, j1 = static_cast<int>(std::ceil(hi[1] - 1e-9)) - 1;
    if (hi[0] > 511.5) i1 = 512;
    if (hi[1] > 511.5) j1 = 512;
    char v = 0;
    if (b.label == BoxLabel::kCleared) v = 1;
    if (b.label == BoxLabel::kUndetermined) v = b.centre_margin > 0.0 ? 3 : 2;
    for (int i = i0; i <= i1; ++i) {
      for (int j = j0; j <= j1; ++j) out[static_cast<size_t>(i * kTruth + j)] = v;
    }
  }
  return out;
}

Score ScorePoly(const std::vector<char>& truth, const std::vector<char>& raster) {
  Score s;
  for (size_t i = 0; i < truth.size(); ++i) {
    const char v = raster[i];
    const char said = (v == 1 || v == 3) ? 1 : 0;
    if (said != truth[i]) s.misclassified += 1.0;
    if (v >= 2) s.undetermined += 1.0;
  }
  s.misclassified /= static_cast<double>(truth.size());
  s.undetermined /= static_cast<double>(truth.size());
  return s;
}

void BM_Polynomial(benchmark::State& state) {
  const AnalyticFamily f = clearance::poly::testing::AllFamilies2D().at(static_cast<size_t>(state.range(0)));
  PolynomialResult r;
  for (auto _ : state) {
    r = clearance::poly::RunPolynomialMethod(f.coefficients, f.space, f.region);
    benchmark::DoNotOptimize(r.boxes.data());
  }
  const Score s = ScorePoly(Truth(f), Raster(f, r));
  state.SetLabel(f.name);
  state.counters["evaluations"] = r.evaluations;
  state.counters["misclassified"] = s.misclassified;
  state.counters["undetermined"] = s.undetermined;
}

void BM_Grid65(benchmark::State& state) {
  const AnalyticFamily f = clearance::poly::testing::AllFamilies2D().at(static_cast<size_t>(state.range(0)));
  std::vector<char> g;
  int evaluations = 0;
  for (auto _ : state) {
    g = GridVerdicts(f, &evaluations);
    benchmark::DoNotOptimize(g.data());
  }
  const Score s = ScoreGrid(Truth(f), g);
  state.SetLabel(f.name);
  state.counters["evaluations"] = evaluations;
  state.counters["misclassified"] = s.misclassified;
}

BENCHMARK(BM_Polynomial)->DenseRange(0, 5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Grid65)->DenseRange(0, 5)->Unit(benchmark::kMillisecond);

// Closed-loop aircraft map on two named parameters (others nominal) in D region `region`.
// Truth: eigenvalues of the closed-loop A by Eigen's real Schur solver (not the characteristic
// polynomial the method sees).
AnalyticFamily AircraftMap(const std::string& model_name, const std::string& scas_name,
                           const std::string& x, double x0, double x1, const std::string& y,
                           double y0, double y1,
                           const clearance::geometry::DRegion& region = clearance::geometry::DRegion::HalfPlane(0.0),
                           const std::string& label = "") {
  auto model = clearance::models::MakeBuiltinModel(model_name);
  auto scas = clearance::models::MakeBuiltinScas(model_name, scas_name);
  Eigen::VectorXd nominal(static_cast<Eigen::Index>(model->parameters().size()));
  for (size_t i = 0; i < model->parameters().size(); ++i) {
    nominal[static_cast<Eigen::Index>(i)] = model->parameters()[i].nominal;
  }
  const int ix = model->ParameterIndex(x), iy = model->ParameterIndex(y);
  auto a_of = [=](const Eigen::VectorXd& xy) {
    Eigen::VectorXd p = nominal;
    p[ix] = xy[0];
    p[iy] = xy[1];
    return clearance::models::Close(*model, *scas, p).system.a;
  };
  AnalyticFamily f;
  f.name = model_name + ":" + scas_name + ":" + x + "x" + y + label;
  f.space = clearance::poly::testing::Box2(x.c_str(), x0, x1, y.c_str(), y0, y1);
  f.region = region;
  f.coefficients = [=](const Eigen::VectorXd& xy) { return clearance::CharPoly(a_of(xy)); };
  f.truth = [=](const Eigen::VectorXd& xy) {
    const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(a_of(xy), false).eigenvalues();
    return region.ContainsAll(ev);
  };
  return f;
}

std::vector<AnalyticFamily> AircraftMaps() {
  return {AircraftMap("qtw", "baseline", "tilt_deg", 0.0, 90.0, "M_w_scale", -2.0, 6.0),
          AircraftMap("mh1000", "K1", "flight_speed_mps", 10.0, 40.0, "mass_kg", 1.0, 6.0),
          // The two maps of deploy/campaigns/mh1000-demo.yaml (Table 2 boxes in SI units).
          AircraftMap("mh1000", "K4", "flight_speed_mps", 11.049, 14.9504, "mass_kg", 1.35171, 1.65108,
                      clearance::geometry::DRegion::HalfPlane(0.2).Intersect(clearance::geometry::DRegion::Sector(0.1))),
          AircraftMap("mh1000", "K4", "flight_speed_mps", 11.049, 14.9504, "pitch_inertia_kgm2", 0.0509895, 0.0623674,
                      clearance::geometry::DRegion::HalfPlane(0.2).Intersect(clearance::geometry::DRegion::Sector(0.1)))};
}

// Eigenvalues at the corners and centre of an aircraft map (to choose a D region that cuts it).
void Eigen5(const std::string& name) {
  for (const auto& f : AircraftMaps()) {
    if (f.name != name) continue;
    for (double u : {0.0, 0.5, 1.0}) {
      for (double v : {0.0, 0.5, 1.0}) {
        const Eigen::VectorXcd r = clearance::poly::PolynomialRoots(f.coefficients(At(f, u, v)));
        std::printf("(%.2f,%.2f):", u, v);
        for (Eigen::Index i = 0; i < r.size(); ++i) std::printf(" %.4f%+.4fj", r[i].real(), r[i].imag());
        std::printf("\n");
      }
    }
  }
}

double Millis(const std::function<void()>& fn, int reps) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < reps; ++i) fn();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / reps;
}

// One markdown table row per family, both methods run in this process.
void Summary() {
  std::printf("| case | poly evals | partition / refit / validation (of which interior) | grid evals | eval ratio | poly misclassified | grid misclassified | poly undetermined | poly ms | grid ms |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<AnalyticFamily> cases = clearance::poly::testing::AllFamilies2D();
  try {
    for (auto& m : AircraftMaps()) cases.push_back(m);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aircraft maps skipped: %s\n", e.what());
  }
  for (const auto& f : cases) {
    PolynomialResult r;
    const double poly_ms = Millis([&] { r = clearance::poly::RunPolynomialMethod(f.coefficients, f.space, f.region); }, 3);
    std::vector<char> g;
    int ge = 0;
    const double grid_ms = Millis([&] { g = GridVerdicts(f, &ge); }, 3);
    const auto truth = Truth(f);
    const Score ps = ScorePoly(truth, Raster(f, r));
    const Score gs = ScoreGrid(truth, g);
    std::printf("| %s | %d | %d / %d / %d (%d) | %d | %.1fx | %.5f | %.5f | %.5f | %.2f | %.2f |\n",
                f.name.c_str(), r.evaluations, r.fit_evaluations - r.refit_evaluations,
                r.refit_evaluations, r.validation_evaluations, r.validation_interior_evaluations, ge,
                static_cast<double>(ge) / r.evaluations, ps.misclassified, gs.misclassified,
                ps.undetermined, poly_ms, grid_ms);
  }
}

// Trade-off table over the method's options (not part of the recorded benchmark).
void Sweep() {
  std::printf("case shift small slice interior | evals fit valid | miscl undet | grid miscl\n");
  std::vector<AnalyticFamily> cases = clearance::poly::testing::AllFamilies2D();
  for (auto& m : AircraftMaps()) cases.push_back(m);
  for (const auto& f : cases) {
    const auto truth = Truth(f);
    int ge = 0;
    const Score gs = ScoreGrid(truth, GridVerdicts(f, &ge));
    for (double boundary_shift : {0.25, 0.5, 1.0}) {
      for (int mode = 0; mode < 8; ++mode) {
        clearance::poly::PolynomialOptions o;  // the defaults, one row per combination
        o.boundary_shift = boundary_shift;
        o.min_cleared_side = (mode & 1) ? 1.0 : 0.0;
        o.boundary_slicing = (mode & 2) != 0;
        o.validation_interior_points = (mode & 4) ? 2 : 1;
        const PolynomialResult r = clearance::poly::RunPolynomialMethod(f.coefficients, f.space, f.region, o);
        const Score s = ScorePoly(truth, Raster(f, r));
        std::printf("%-12.12s %.2f %.0f %d %d | %5d %5d %5d | %.5f %.5f | %.5f\n", f.name.c_str(), boundary_shift,
                    o.min_cleared_side, o.boundary_slicing ? 1 : 0, o.validation_interior_points, r.evaluations,
                    r.fit_evaluations, r.validation_evaluations, s.misclassified, s.undetermined, gs.misclassified);
      }
    }
  }
}

void Ascii(const std::string& name) {
  std::vector<AnalyticFamily> cases = clearance::poly::testing::AllFamilies2D();
  for (auto& m : AircraftMaps()) cases.push_back(m);
  for (const auto& f : cases) {
    if (f.name != name) continue;
    const PolynomialResult r = clearance::poly::RunPolynomialMethod(f.coefficients, f.space, f.region);
    const auto truth = Truth(f);
    const auto raster = Raster(f, r);
    // Rows: q from top to bottom; columns: p. '#' cleared ok, '.' not cleared ok, 'X' cleared but
    // unstable, 'o' not cleared but stable, '?' undetermined.
    for (int j = kTruth - 1; j >= 0; j -= 8) {
      for (int i = 0; i < kTruth; i += 4) {
        const size_t at = static_cast<size_t>(i * kTruth + j);
        const char v = raster[at], t = truth[at];
        char c = v >= 2 ? '?' : (v == 1 ? (t ? '#' : 'X') : (t ? 'o' : '.'));
        std::putchar(c);
      }
      std::putchar('\n');
    }
    std::printf("evaluations %d, boxes %zu, partition %d, validation failures %d\n", r.evaluations,
                r.boxes.size(), r.partition_boxes, r.validation_failures);
  }
}

}  // namespace

int main(int argc, char** argv) {
  bool summary = false;
  std::string ascii;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--summary") == 0) {
      summary = true;
    } else if (std::strcmp(argv[i], "--sweep") == 0) {
      Sweep();
      return 0;
    } else if (std::strncmp(argv[i], "--eig=", 6) == 0) {
      Eigen5(argv[i] + 6);
      return 0;
    } else if (std::strncmp(argv[i], "--ascii=", 8) == 0) {
      ascii = argv[i] + 8;
    } else {
      rest.push_back(argv[i]);
    }
  }
  if (!ascii.empty()) {
    Ascii(ascii);
    return 0;
  }
  if (summary) {
    Summary();
    return 0;
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
