// One step of dob's controller (controller.md §2–§4 and §6b: control law (2), two-stage
// observer (4w), (5), forward Euler over one period, §7) computed with Pinocchio, to time
// against the step that `dob generate` emits. Per step: CRBA for M, the Coriolis matrix C,
// the generalized gravity G, one Cholesky solve of M for â (3), and the observer update:
//
//   z1 = q − q_d, z2 = (q̇ − q̇_d) + Λ z1, q̇r = q̇_d − Λ z1, q̈r = q̈_d − Λ (q̇ − q̇_d)
//   τ̂d = ζ − αL q̇, η̂ = χ − K2 q̇
//   τ = clamp(M q̈r + C q̇r + G − K1 z2 + τ̂d, ±effort)
//   â = M⁻¹ (τ − C q̇ − G − τ̂d)
//   ζ ← ζ + h (η̂ − (γ/α) M z2 + αL â), χ ← χ + h K2 â
//
// Usage: step MODEL.txt GAINS.txt. MODEL.txt is the robot's Pinocchio model as a text archive
// (run.sh writes it with the `pin` wheel's Python URDF parser, so that every Pinocchio
// algorithm here is compiled from the headers with this file's flags and no precompiled
// Pinocchio code is linked). GAINS.txt holds, whitespace-separated: n, then Λ, K1, L,
// K2 (n×n each, row-major), γ, α and the period h (written by run.sh from a design record).
// Prints the torque of the first step after the start at a fixed state (to check it against
// the emitted crate's), then the median time per step over repeated runs.

#include <pinocchio/algorithm/cholesky.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/serialization.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <vector>

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Gains {
  MatrixXd lambda, k1, l, k2, alpha_l;
  double gamma = 0, alpha = 0, period = 0;
  VectorXd effort;
};

struct Reference {
  VectorXd q, qd, qdd;
};

// (ζ, χ), started as in §4: ζ = αL q̇, χ = K2 q̇, so that τ̂d = η̂ = 0.
struct Observer {
  VectorXd zeta, chi;
  Observer(const Gains& g, const VectorXd& qd) : zeta(g.alpha_l * qd), chi(g.k2 * qd) {}
};

static MatrixXd read_matrix(std::ifstream& in, int n) {
  MatrixXd m(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) in >> m(i, j);
  return m;
}

static Gains read_gains(const char* path, const pinocchio::Model& model) {
  std::ifstream in(path);
  int n = 0;
  in >> n;
  if (!in || n != model.nv) throw std::runtime_error("the gains do not fit the model");
  Gains g;
  g.lambda = read_matrix(in, n);
  g.k1 = read_matrix(in, n);
  g.l = read_matrix(in, n);
  g.k2 = read_matrix(in, n);
  in >> g.gamma >> g.alpha >> g.period;
  if (!in) throw std::runtime_error("truncated gains file");
  g.alpha_l = g.alpha * g.l;
  g.effort = model.upperEffortLimit;
  return g;
}

// One sampling step; returns the torque to apply and advances the observer.
static VectorXd step(const pinocchio::Model& model, pinocchio::Data& data, const Gains& g,
                     Observer& s, const VectorXd& q, const VectorXd& qd, const Reference& r) {
  const VectorXd z1 = q - r.q;
  const VectorXd velocity_error = qd - r.qd;
  const VectorXd z2 = velocity_error + g.lambda * z1;
  const VectorXd qd_r = r.qd - g.lambda * z1;
  const VectorXd qdd_r = r.qdd - g.lambda * velocity_error;
  const VectorXd tau_hat = s.zeta - g.alpha_l * qd;
  const VectorXd eta_hat = s.chi - g.k2 * qd;

  pinocchio::crba(model, data, q);
  data.M.triangularView<Eigen::StrictlyLower>() =
      data.M.transpose().triangularView<Eigen::StrictlyLower>();
  pinocchio::computeCoriolisMatrix(model, data, q, qd);
  pinocchio::computeGeneralizedGravity(model, data, q);

  VectorXd tau = data.M * qdd_r + data.C * qd_r + data.g - g.k1 * z2 + tau_hat;
  tau = tau.cwiseMin(g.effort).cwiseMax(-g.effort);

  VectorXd a_hat = tau - data.C * qd - data.g - tau_hat;
  pinocchio::cholesky::decompose(model, data);
  pinocchio::cholesky::solve(model, data, a_hat);

  const VectorXd drift = eta_hat - (g.gamma / g.alpha) * (data.M * z2);
  s.zeta += g.period * (drift + g.alpha_l * a_hat);
  s.chi += g.period * (g.k2 * a_hat);
  return tau;
}

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s MODEL.txt GAINS.txt\n", argv[0]);
    return 2;
  }
  pinocchio::Model model;
  model.loadFromText(argv[1]);
  pinocchio::Data data(model);
  const Gains g = read_gains(argv[2], model);
  const int n = model.nv;

  // The state of the emitted crates' benchmark (generated/*/benches/step.rs).
  const VectorXd q = VectorXd::Constant(n, 0.3), qd = VectorXd::Constant(n, 0.2);
  const Reference r{VectorXd::Constant(n, 0.25), VectorXd::Constant(n, 0.1),
                    VectorXd::Constant(n, 0.05)};

  Observer first(g, qd);
  const VectorXd tau = step(model, data, g, first, q, qd, r);
  std::printf("first-step torque:");
  for (int i = 0; i < n; ++i) std::printf(" %.17g", tau[i]);
  std::printf("\n");

  // Each run starts the observer afresh, so that the repeated steps at one frozen state stay
  // in the range a real loop sees; the median over runs discards the runs that a shared
  // machine disturbs.
  constexpr int runs = 41, steps = 20000;
  std::vector<double> per_step;
  double sink = 0;
  for (int k = 0; k < runs; ++k) {
    Observer s(g, qd);
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < steps; ++i) sink += step(model, data, g, s, q, qd, r)[0];
    const auto stop = std::chrono::steady_clock::now();
    per_step.push_back(std::chrono::duration<double, std::nano>(stop - start).count() / steps);
  }
  std::sort(per_step.begin(), per_step.end());
  std::printf("pinocchio step: median %.1f ns, min %.1f ns (%d runs of %d steps; checksum %g)\n",
              per_step[runs / 2], per_step[0], runs, steps, sink);
  return 0;
}
