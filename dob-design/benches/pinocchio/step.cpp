// One step of dob's controller computed with Pinocchio, to time against the step that
// `dob generate` emits, for either structure of the design record (run.sh writes its gains):
//
// momentum (controller.md §6c, §7: control law (2m), momentum observer (4m) on p = M q̇, the
// momentum rate (7), forward Euler over one period). Per step: CRBA for M, the Coriolis
// matrix C, the generalized gravity G, and the update, with Λ, A, B diagonal (the vectors λ,
// a, b) and k1 scalar:
//
//   z1 = q − q_d, z2 = (q̇ − q̇_d) + λ∘z1, q̇r = q̇_d − λ∘z1, q̈r = q̈_d − λ∘(q̇ − q̇_d)
//   p = M q̇, τ̂d = ζ − a∘p, η̂ = χ − b∘p
//   τ = clamp(M (q̈r − k1 z2) + C q̇r + G + τ̂d, ±effort)
//   r = τ + Cᵀq̇ − G − τ̂d
//   ζ ← ζ + h (η̂ − (γ/α) z2 + a∘r), χ ← χ + h b∘r
//
// weighted (§2–§4 and §6b: control law (2), two-stage observer (4w), (5)). Per step: CRBA, C,
// G, one Cholesky solve of M for â (3), and the update, with Λ, K1, L, K2 as matrices:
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
// Pinocchio code is linked). GAINS.txt holds, whitespace-separated, the structure's name and n,
// then for `momentum` λ, k1, a, b (the diagonals of Λ, A, B, n entries each), for `weighted`
// Λ, K1, L, K2 (n×n each, row-major); then γ, α and the period h.
// Prints the torque of the first step after the start at a fixed state (to check it against
// the emitted crate's), then the median and the minimum time per step over repeated runs.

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
#include <string>
#include <vector>

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Reference {
  VectorXd q, qd, qdd;
};

static MatrixXd read_matrix(std::ifstream& in, int n) {
  MatrixXd m(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) in >> m(i, j);
  return m;
}

static VectorXd read_vector(std::ifstream& in, int n) {
  VectorXd v(n);
  for (int i = 0; i < n; ++i) in >> v(i);
  return v;
}

// M(q) into data.M, both triangles (CRBA fills the upper one).
static void mass_matrix(const pinocchio::Model& model, pinocchio::Data& data, const VectorXd& q) {
  pinocchio::crba(model, data, q);
  data.M.triangularView<Eigen::StrictlyLower>() =
      data.M.transpose().triangularView<Eigen::StrictlyLower>();
}

// The momentum structure (§6c): Λ = diag(λ), A = diag(a), B = diag(b), k1 scalar.
struct Momentum {
  VectorXd lambda, a, b, effort;
  double k1 = 0, coupling = 0, period = 0;

  // (ζ, χ), started as in §6c: ζ = a∘p, χ = b∘p with p = M(q) q̇, so that τ̂d = η̂ = 0.
  struct Observer {
    VectorXd zeta, chi;
  };

  Observer start(const pinocchio::Model& model, pinocchio::Data& data, const VectorXd& q,
                 const VectorXd& qd) const {
    mass_matrix(model, data, q);
    const VectorXd p = data.M * qd;
    return {a.cwiseProduct(p), b.cwiseProduct(p)};
  }

  // One sampling step; returns the torque to apply and advances the observer.
  VectorXd step(const pinocchio::Model& model, pinocchio::Data& data, Observer& s,
                const VectorXd& q, const VectorXd& qd, const Reference& r) const {
    const VectorXd z1 = q - r.q;
    const VectorXd velocity_error = qd - r.qd;
    const VectorXd z2 = velocity_error + lambda.cwiseProduct(z1);
    const VectorXd qd_r = r.qd - lambda.cwiseProduct(z1);
    const VectorXd qdd_r = r.qdd - lambda.cwiseProduct(velocity_error);

    mass_matrix(model, data, q);
    pinocchio::computeCoriolisMatrix(model, data, q, qd);
    pinocchio::computeGeneralizedGravity(model, data, q);

    const VectorXd p = data.M * qd;
    const VectorXd tau_hat = s.zeta - a.cwiseProduct(p);
    const VectorXd eta_hat = s.chi - b.cwiseProduct(p);
    VectorXd tau = data.M * (qdd_r - k1 * z2) + data.C * qd_r + data.g + tau_hat;
    tau = tau.cwiseMin(effort).cwiseMax(-effort);

    const VectorXd rate = tau + data.C.transpose() * qd - data.g - tau_hat;
    s.zeta += period * (eta_hat - coupling * z2 + a.cwiseProduct(rate));
    s.chi += period * b.cwiseProduct(rate);
    return tau;
  }
};

// The weighted structure (§6b): Λ, K1, L, K2 as matrices.
struct Weighted {
  MatrixXd lambda, k1, alpha_l, k2;
  VectorXd effort;
  double coupling = 0, period = 0;

  // (ζ, χ), started as in §4: ζ = αL q̇, χ = K2 q̇, so that τ̂d = η̂ = 0.
  struct Observer {
    VectorXd zeta, chi;
  };

  Observer start(const pinocchio::Model&, pinocchio::Data&, const VectorXd&,
                 const VectorXd& qd) const {
    return {alpha_l * qd, k2 * qd};
  }

  // One sampling step; returns the torque to apply and advances the observer.
  VectorXd step(const pinocchio::Model& model, pinocchio::Data& data, Observer& s,
                const VectorXd& q, const VectorXd& qd, const Reference& r) const {
    const VectorXd z1 = q - r.q;
    const VectorXd velocity_error = qd - r.qd;
    const VectorXd z2 = velocity_error + lambda * z1;
    const VectorXd qd_r = r.qd - lambda * z1;
    const VectorXd qdd_r = r.qdd - lambda * velocity_error;
    const VectorXd tau_hat = s.zeta - alpha_l * qd;
    const VectorXd eta_hat = s.chi - k2 * qd;

    mass_matrix(model, data, q);
    pinocchio::computeCoriolisMatrix(model, data, q, qd);
    pinocchio::computeGeneralizedGravity(model, data, q);

    VectorXd tau = data.M * qdd_r + data.C * qd_r + data.g - k1 * z2 + tau_hat;
    tau = tau.cwiseMin(effort).cwiseMax(-effort);

    VectorXd a_hat = tau - data.C * qd - data.g - tau_hat;
    pinocchio::cholesky::decompose(model, data);
    pinocchio::cholesky::solve(model, data, a_hat);

    const VectorXd drift = eta_hat - coupling * (data.M * z2);
    s.zeta += period * (drift + alpha_l * a_hat);
    s.chi += period * (k2 * a_hat);
    return tau;
  }
};

// γ/α and h, the end of every gains file (γ, α, h), and α.
static double read_tail(std::ifstream& in, double& coupling, double& period) {
  double gamma = 0, alpha = 0;
  in >> gamma >> alpha >> period;
  if (!in) throw std::runtime_error("truncated gains file");
  coupling = gamma / alpha;
  return alpha;
}

// The first-step torque, then the timing (see the file's documentation).
template <class Gains>
static int run(const pinocchio::Model& model, const Gains& g) {
  pinocchio::Data data(model);
  const int n = model.nv;

  // The state of the emitted crates' benchmark (generated/*/benches/step.rs).
  const VectorXd q = VectorXd::Constant(n, 0.3), qd = VectorXd::Constant(n, 0.2);
  const Reference r{VectorXd::Constant(n, 0.25), VectorXd::Constant(n, 0.1),
                    VectorXd::Constant(n, 0.05)};

  auto first = g.start(model, data, q, qd);
  const VectorXd tau = g.step(model, data, first, q, qd, r);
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
    auto s = g.start(model, data, q, qd);
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < steps; ++i) sink += g.step(model, data, s, q, qd, r)[0];
    const auto stop = std::chrono::steady_clock::now();
    per_step.push_back(std::chrono::duration<double, std::nano>(stop - start).count() / steps);
  }
  std::sort(per_step.begin(), per_step.end());
  std::printf("pinocchio step: median %.1f ns, min %.1f ns (%d runs of %d steps; checksum %g)\n",
              per_step[runs / 2], per_step[0], runs, steps, sink);
  return 0;
}

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s MODEL.txt GAINS.txt\n", argv[0]);
    return 2;
  }
  pinocchio::Model model;
  model.loadFromText(argv[1]);
  std::ifstream in(argv[2]);
  std::string structure;
  int n = 0;
  in >> structure >> n;
  if (!in || n != model.nv) throw std::runtime_error("the gains do not fit the model");
  std::printf("structure: %s\n", structure.c_str());
  if (structure == "momentum") {
    Momentum g;
    g.lambda = read_vector(in, n);
    in >> g.k1;
    g.a = read_vector(in, n);
    g.b = read_vector(in, n);
    read_tail(in, g.coupling, g.period);
    g.effort = model.upperEffortLimit;
    return run(model, g);
  }
  if (structure == "weighted") {
    Weighted g;
    g.lambda = read_matrix(in, n);
    g.k1 = read_matrix(in, n);
    const MatrixXd l = read_matrix(in, n);
    g.k2 = read_matrix(in, n);
    g.alpha_l = read_tail(in, g.coupling, g.period) * l;
    g.effort = model.upperEffortLimit;
    return run(model, g);
  }
  std::fprintf(stderr, "%s: the structure '%s' is neither 'momentum' nor 'weighted'\n", argv[2],
               structure.c_str());
  return 2;
}
