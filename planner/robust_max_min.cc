#include "planner/robust_max_min.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <limits>
#include <nlopt.hpp>
#include <stdexcept>

#include "geometry/demand.h"

namespace finemotion::planner {
namespace {

constexpr std::array<int, 16> kPrimes = {2,  3,  5,  7,  11, 13, 17, 19,
                                         23, 29, 31, 37, 41, 43, 47, 53};
// Corners are enumerated up to this dimension (2^10 = 1024 evaluations).
constexpr int kMaxCornerDimension = 10;
// The local polish after DIRECT-L: enough for a smooth margin to settle to ~1e-12 of the box.
constexpr int kPolishEvaluations = 400;
constexpr double kPolishXtolRel = 1e-12;
// Stop the exchange loop when the worst case has not improved by `tolerance` in this many
// rounds (the outer solve is then stuck, usually at a non-smooth kink of the epigraph).
constexpr int kStallRounds = 4;

void CheckBox(const SearchBox& box, const char* name) {
  if (box.lower.size() != box.upper.size()) {
    throw std::invalid_argument(std::string(name) + ": lower and upper differ in size");
  }
  for (int i = 0; i < box.size(); ++i) {
    if (!std::isfinite(box.lower(i)) || !std::isfinite(box.upper(i)) ||
        box.lower(i) > box.upper(i)) {
      throw std::invalid_argument(std::string(name) + ": side " + std::to_string(i) +
                                  " must be finite with lower <= upper");
    }
  }
}

// The sides of a box that have a width: the optimisers work on those only (DIRECT divides
// by the width, and a zero-width side is a constant anyway).
std::vector<int> FreeSides(const SearchBox& box) {
  std::vector<int> free;
  for (int i = 0; i < box.size(); ++i) {
    if (box.upper(i) > box.lower(i)) free.push_back(i);
  }
  return free;
}

Eigen::VectorXd Expand(const SearchBox& box, const std::vector<int>& free, const double* z) {
  Eigen::VectorXd u = box.lower;
  for (std::size_t k = 0; k < free.size(); ++k) u(free[k]) = z[k];
  return u;
}

// f(x, ·) on the free sides, remembering the smallest value seen (the optimisers' own
// return codes are not needed: the best point evaluated is the answer).
struct InnerProblem {
  const MarginFunction* f;
  const Eigen::VectorXd* x;
  const SearchBox* box;
  std::vector<int> free;
  WorstCase best;
  double Evaluate(const double* z) {
    const Eigen::VectorXd u = Expand(*box, free, z);
    const double value = (*f)(*x, u);
    FM_DEMAND(std::isfinite(value), "margin function returned a non-finite value");
    if (value < best.value) best = {u, value};
    return value;
  }
};

double InnerObjective(const std::vector<double>& z, std::vector<double>& /*grad*/, void* data) {
  return static_cast<InnerProblem*>(data)->Evaluate(z.data());
}

void RunQuietly(nlopt::opt& opt, std::vector<double>& z) {
  double value = 0;
  try {
    opt.optimize(z, value);
  } catch (const std::exception&) {
    // roundoff_limited or a forced stop: the best point is already recorded.
  }
}

void ForEachCorner(const SearchBox& box, const std::vector<int>& free,
                   const std::function<void(const Eigen::VectorXd&)>& visit) {
  const int k = static_cast<int>(free.size());
  if (k > kMaxCornerDimension) return;
  for (long mask = 0; mask < (1L << k); ++mask) {
    Eigen::VectorXd u = box.lower;
    for (int i = 0; i < k; ++i)
      u(free[i]) = (mask >> i) & 1 ? box.upper(free[i]) : box.lower(free[i]);
    visit(u);
  }
}

// The epigraph max t s.t. f(x, u) ≥ t for u in U, over the design's free sides and t.
struct OuterProblem {
  const MarginFunction* f;
  const SearchBox* box;
  std::vector<int> free;
  const std::vector<Eigen::VectorXd>* worst_cases;
};

struct OuterConstraint {
  OuterProblem* problem;
  std::size_t k;
};

double OuterObjective(const std::vector<double>& z, std::vector<double>& /*grad*/, void* /*data*/) {
  return z.back();  // t
}

double OuterConstraintValue(const std::vector<double>& z, std::vector<double>& /*grad*/,
                            void* data) {
  const auto* c = static_cast<OuterConstraint*>(data);
  const OuterProblem& p = *c->problem;
  const Eigen::VectorXd x = Expand(*p.box, p.free, z.data());
  return z.back() - (*p.f)(x, (*p.worst_cases)[c->k]);  // t − f ≤ 0
}

double MinOver(const MarginFunction& f, const Eigen::VectorXd& x,
               const std::vector<Eigen::VectorXd>& worst_cases, Eigen::VectorXd* where) {
  double t = std::numeric_limits<double>::infinity();
  for (const Eigen::VectorXd& u : worst_cases) {
    const double value = f(x, u);
    FM_DEMAND(std::isfinite(value), "margin function returned a non-finite value");
    if (value < t) {
      t = value;
      if (where != nullptr) *where = u;
    }
  }
  return t;
}

Eigen::VectorXd SolveOuter(const MarginFunction& f, const SearchBox& design,
                           const std::vector<Eigen::VectorXd>& worst_cases,
                           const Eigen::VectorXd& start, const RobustOptions& options) {
  OuterProblem problem{&f, &design, FreeSides(design), &worst_cases};
  if (problem.free.empty()) return start;
  const int n = static_cast<int>(problem.free.size()) + 1;
  nlopt::opt opt(nlopt::LN_COBYLA, n);
  std::vector<double> lower(n, -HUGE_VAL), upper(n, HUGE_VAL), step(n), z(n);
  const double t0 = MinOver(f, start, worst_cases, nullptr);
  for (int k = 0; k + 1 < n; ++k) {
    const int i = problem.free[k];
    lower[k] = design.lower(i);
    upper[k] = design.upper(i);
    step[k] = 0.1 * (design.upper(i) - design.lower(i));
    z[k] = start(i);
  }
  z[n - 1] = t0;
  step[n - 1] = std::max(0.1 * std::abs(t0), 1e-9);
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_initial_step(step);
  opt.set_max_objective(OuterObjective, nullptr);
  std::vector<OuterConstraint> constraints;
  constraints.reserve(worst_cases.size());
  for (std::size_t k = 0; k < worst_cases.size(); ++k) constraints.push_back({&problem, k});
  for (OuterConstraint& c : constraints) {
    opt.add_inequality_constraint(OuterConstraintValue, &c, options.tolerance);
  }
  opt.set_maxeval(options.outer_evaluations);
  opt.set_xtol_rel(1e-12);
  RunQuietly(opt, z);
  // COBYLA may end slightly infeasible: judge its point by the true min over U, and keep
  // the start if that is better.
  const Eigen::VectorXd x = Expand(design, problem.free, z.data());
  return MinOver(f, x, worst_cases, nullptr) >= t0 ? x : start;
}

}  // namespace

Eigen::VectorXd HaltonPoint(long n, int dim) {
  FM_DEMAND(n >= 1 && dim >= 0 && dim <= static_cast<int>(kPrimes.size()),
            "HaltonPoint: n >= 1 and at most 16 dimensions");
  Eigen::VectorXd point(dim);
  for (int d = 0; d < dim; ++d) {
    const int base = kPrimes[d];
    double value = 0, scale = 1.0 / base;
    for (long i = n; i > 0; i /= base, scale /= base)
      value += scale * static_cast<double>(i % base);
    point(d) = value;
  }
  return point;
}

WorstCase FindWorstCase(const MarginFunction& f, const Eigen::VectorXd& x, const SearchBox& box,
                        const RobustOptions& options) {
  CheckBox(box, "uncertainty box");
  InnerProblem problem{
      &f, &x, &box, FreeSides(box), {box.Centre(), std::numeric_limits<double>::infinity()}};
  const int n = static_cast<int>(problem.free.size());
  std::vector<double> z(n), lower(n), upper(n);
  for (int k = 0; k < n; ++k) {
    lower[k] = box.lower(problem.free[k]);
    upper[k] = box.upper(problem.free[k]);
  }
  {
    const Eigen::VectorXd c = box.Centre();
    for (int k = 0; k < n; ++k) z[k] = c(problem.free[k]);
    problem.Evaluate(z.data());
  }
  ForEachCorner(box, problem.free, [&](const Eigen::VectorXd& u) {
    for (int k = 0; k < n; ++k) z[k] = u(problem.free[k]);
    problem.Evaluate(z.data());
  });
  if (n > 0) {
    nlopt::opt global(nlopt::GN_DIRECT_L, n);
    global.set_lower_bounds(lower);
    global.set_upper_bounds(upper);
    global.set_min_objective(InnerObjective, &problem);
    global.set_maxeval(options.inner_evaluations);
    for (int k = 0; k < n; ++k) z[k] = 0.5 * (lower[k] + upper[k]);
    RunQuietly(global, z);
    nlopt::opt local(nlopt::LN_COBYLA, n);
    local.set_lower_bounds(lower);
    local.set_upper_bounds(upper);
    local.set_min_objective(InnerObjective, &problem);
    local.set_maxeval(kPolishEvaluations);
    local.set_xtol_rel(kPolishXtolRel);
    std::vector<double> step(n);
    for (int k = 0; k < n; ++k) step[k] = 0.01 * (upper[k] - lower[k]);
    local.set_initial_step(step);
    for (int k = 0; k < n; ++k) z[k] = problem.best.u(problem.free[k]);
    RunQuietly(local, z);
  }
  return problem.best;
}

WorstCase DenseRecheck(const MarginFunction& f, const Eigen::VectorXd& x, const SearchBox& box,
                       int samples) {
  CheckBox(box, "uncertainty box");
  const std::vector<int> free = FreeSides(box);
  WorstCase best{box.Centre(), f(x, box.Centre())};
  auto visit = [&](const Eigen::VectorXd& u) {
    const double value = f(x, u);
    FM_DEMAND(std::isfinite(value), "margin function returned a non-finite value");
    if (value < best.value) best = {u, value};
  };
  ForEachCorner(box, free, visit);
  const int k = static_cast<int>(free.size());
  if (k > 0) {
    for (long i = 1; i <= samples; ++i) {
      const Eigen::VectorXd h = HaltonPoint(i, k);
      Eigen::VectorXd u = box.lower;
      for (int j = 0; j < k; ++j) {
        u(free[j]) = box.lower(free[j]) + h(j) * (box.upper(free[j]) - box.lower(free[j]));
      }
      visit(u);
    }
  }
  return best;
}

RobustResult SolveRobustMaxMin(const MarginFunction& f, const SearchBox& design,
                               const SearchBox& uncertainty, const Eigen::VectorXd& start,
                               const RobustOptions& options) {
  CheckBox(design, "design box");
  CheckBox(uncertainty, "uncertainty box");
  if (start.size() != design.size() || ((start - design.lower).array() < 0).any() ||
      ((design.upper - start).array() < 0).any()) {
    throw std::invalid_argument("SolveRobustMaxMin: the start must lie in the design box");
  }
  // The first worst cases: the centre and the corners.
  std::vector<Eigen::VectorXd> worst_cases = {uncertainty.Centre()};
  ForEachCorner(uncertainty, FreeSides(uncertainty),
                [&](const Eigen::VectorXd& u) { worst_cases.push_back(u); });

  RobustResult result;
  Eigen::VectorXd x = start;
  double best_worst = -std::numeric_limits<double>::infinity();
  int stalled = 0;
  WorstCase worst, recheck;
  double t = 0;
  for (;;) {
    x = SolveOuter(f, design, worst_cases, x, options);
    ++result.rounds;
    t = MinOver(f, x, worst_cases, nullptr);
    worst = FindWorstCase(f, x, uncertainty, options);
    const bool last = result.rounds >= options.max_rounds;
    if (worst.value > best_worst + options.tolerance) {
      best_worst = worst.value;
      stalled = 0;
    } else if (++stalled >= kStallRounds) {
      recheck = DenseRecheck(f, x, uncertainty, options.recheck_samples);
      break;
    }
    if (worst.value < t - options.tolerance && !last) {
      worst_cases.push_back(worst.u);
      continue;
    }
    recheck = DenseRecheck(f, x, uncertainty, options.recheck_samples);
    if (recheck.value < t - options.tolerance && !last) {
      worst_cases.push_back(recheck.u);
      continue;
    }
    result.converged =
        worst.value >= t - options.tolerance && recheck.value >= t - options.tolerance;
    break;
  }
  Eigen::VectorXd at;
  const double t_final = MinOver(f, x, worst_cases, &at);
  result.design = x;
  result.worst_case = {at, t_final};
  if (worst.value < result.worst_case.value) result.worst_case = worst;
  if (recheck.value < result.worst_case.value) result.worst_case = recheck;
  result.margin = result.worst_case.value;
  result.worst_cases = static_cast<int>(worst_cases.size());
  result.recheck_samples = options.recheck_samples;
  result.recheck_min = recheck.value;
  return result;
}

}  // namespace finemotion::planner
