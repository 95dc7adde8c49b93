#pragma once
// A semi-infinite max–min: choose a design x in a box to maximise the worst case over an
// uncertainty u in another box of a margin f(x, u),
//
//   max_x  min_u  f(x, u),
//
// solved by the exchange method (Blankenship & Falk 1976): keep a finite set U of worst
// cases; the outer problem max t s.t. f(x, u) ≥ t for u in U (the epigraph, NLopt's COBYLA:
// derivative-free, inequality constraints) gives x; the inner problem min_u f(x, u) (NLopt's
// DIRECT-L, a deterministic global search, polished by BOBYQA) gives that x's worst case,
// which joins U. It stops when the worst case no longer beats the epigraph (within
// `tolerance`) or stops improving.
//
// The result is then re-checked on a dense, deterministic sample of the uncertainty box (a
// Halton sequence plus the box's corners). A sample below the worst case found is added to U
// and the rounds go on; the margin reported is the smallest value seen at the final design,
// so no re-check sample is ever below it. That is evidence over a dense sample and a global
// search, not a proof: certificates say so.
//
// Everything is deterministic: the same problem gives the same bytes.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

namespace finemotion::planner {

struct SearchBox {
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;  // each ≥ lower; a zero-width side is a fixed value
  int size() const { return static_cast<int>(lower.size()); }
  Eigen::VectorXd Centre() const { return 0.5 * (lower + upper); }
};

// f(x, u): larger is better. Must be finite on the boxes.
using MarginFunction = std::function<double(const Eigen::VectorXd& x, const Eigen::VectorXd& u)>;

struct RobustOptions {
  int max_rounds = 30;
  double tolerance = 1e-10;      // in f's units: when the worst case is this close, stop
  int inner_evaluations = 3000;  // DIRECT-L budget per inner solve
  int outer_evaluations = 4000;  // COBYLA budget per outer solve
  int recheck_samples = 10000;   // Halton points, plus the 2^k corners when k ≤ 10
};

struct WorstCase {
  Eigen::VectorXd u;  // the minimiser found
  double value = 0;   // f(x, u)
};

// The worst case of f(x, ·) over `box`: DIRECT-L then BOBYQA from its best point, and the
// corners and centre (the usual extremes of margins linear in a parameter).
WorstCase FindWorstCase(const MarginFunction& f, const Eigen::VectorXd& x, const SearchBox& box,
                        const RobustOptions& options = {});

// The dense re-check: the smallest f(x, u) over the Halton sample and the corners.
WorstCase DenseRecheck(const MarginFunction& f, const Eigen::VectorXd& x, const SearchBox& box,
                       int samples);

struct RobustResult {
  Eigen::VectorXd design;
  double margin = 0;     // min over every u seen at `design`: the certified worst case
  WorstCase worst_case;  // where `margin` is reached
  int rounds = 0;        // outer solves
  int worst_cases = 0;   // |U| at the end
  int recheck_samples = 0;
  double recheck_min = 0;  // the dense re-check's smallest value at `design` (≥ margin)
  bool converged = false;  // the exchange loop met its tolerance before max_rounds
};

// Demands boxes with finite sides, lower ≤ upper, and `start` inside the design box.
RobustResult SolveRobustMaxMin(const MarginFunction& f, const SearchBox& design,
                               const SearchBox& uncertainty, const Eigen::VectorXd& start,
                               const RobustOptions& options = {});

// The n-th point (n ≥ 1) of the Halton sequence in [0, 1)^dim (bases 2, 3, 5, 7, …).
Eigen::VectorXd HaltonPoint(long n, int dim);

}  // namespace finemotion::planner
