#pragma once
// One velocity-level time step with exact Coulomb friction for any plant with nv generalized
// velocities (Stewart-Trinkle / Anitescu-Potra; PHYSICS.md §9, docs/simulator.md):
//
//   M (v+ - v) = f_free + N lambda_n + D beta                       (impulses, N s)
//   0 <= lambda_n  _|_  N' v+ + phi / h           >= 0              (no gap below zero)
//   0 <= beta      _|_  D' v+ + E gamma            >= 0             (maximal dissipation)
//   0 <= gamma     _|_  mu lambda_n - E' beta      >= 0             (inside the cone)
//
// with N the normal rows, D the friction-edge rows (2 edges +-t in the plane, k edges around
// the normal in 3D: a polyhedral cone inscribed in the Coulomb cone), gamma the sliding-speed
// multiplier. Solved as one LCP by Lemke's method (sim/lcp.h). The free body
// (sim/free_body.h) and an arm holding the peg pose the same problem: only M, f_free and the
// contact Jacobians differ.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cstdint>
#include <string_view>
#include <vector>

#include "sim/lcp.h"

namespace finemotion::sim {

// One contact as the step sees it. Frame H is the frame the contact model works in (the hole
// frame); the normal points from the hole part into the peg.
struct ContactJacobian {
  Eigen::Vector3d p_H = Eigen::Vector3d::Zero();      // m, where the impulse acts (reporting)
  Eigen::Vector3d nhat_H = Eigen::Vector3d::UnitZ();  // unit normal, hole part -> peg
  Eigen::MatrixXd J_point;  // 3 x nv: the velocity in H of the peg's material point at p_H
                            // is J_point v (an arm: the flange's point Jacobian at p_H)
  double mu = 0;            // Coulomb coefficient, >= 0
  double phi = 0;           // m, gap at the start of the step (negative: penetration)
};

struct ContactDynamicsOptions {
  // Planar plants move in the x-y plane of H: two friction edges +-t with t = z x n. Spatial
  // plants get `friction_edges` edges around the normal (inscribed: each edge on the Coulomb
  // cone, so every friction impulse the step produces is inside the true cone). 8 edges make
  // the largest tangential force the polyhedral cone can give in a direction between two
  // edges cos(pi/8) = 92.4 % of mu lambda_n; along an edge it is exact.
  bool planar = false;
  int friction_edges = 8;
  LcpOptions lcp;
  // Use the ContactWarmStart a plant passes (below). Off by default, because it changes
  // verdicts, not only cost: where the LCP has several exact solutions (a peg in two-point
  // contact that may stick or slide), the last step's active set keeps a sticking peg stuck
  // where Lemke from its standard start picks sliding. Measured: the planar_two_point
  // tilted_peg baseline succeeds in 100 % of 200 trials cold and 87 % warm (26 jammed), while
  // the planned strategies barely change (one_point 99.8 -> 99.7 % of 1000, two_point 100 %).
  // Which of the two is physics is not decidable for rigid bodies (docs/simulator.md).
  bool warm_start = false;
};

enum class ContactSolveStatus {
  kOk,            // LCP solved within its residual tolerance
  kLcpFailed,     // Lemke failed (see lcp_status), also with compliance: the impulses are
                  // the frictionless problem's if that solves, else zero (v+ = free velocity)
  kInaccurate,    // Lemke terminated above the residual tolerance; its answer is used
  kInvalidInput,  // non-finite or mismatched input; impulses zero, v+ = v
};
std::string_view ToString(ContactSolveStatus status);

struct ContactImpulse {
  double normal = 0;                                       // N s, lambda_n >= 0
  Eigen::Vector3d tangential_H = Eigen::Vector3d::Zero();  // N s, friction impulse in H
  Eigen::Vector3d impulse_H = Eigen::Vector3d::Zero();     // N s, normal * nhat + tangential
  double slip_multiplier = 0;  // gamma (m/s): the sliding speed at this contact; 0 = sticking
};

struct ContactStepResult {
  Eigen::VectorXd v_next;                // nv, v+
  std::vector<ContactImpulse> impulses;  // one per input contact, same order
  ContactSolveStatus status = ContactSolveStatus::kOk;
  LcpStatus lcp_status = LcpStatus::kSolved;
  int lcp_size = 0;     // unknowns of the LCP (contacts + edges + contacts with friction)
  int pivots = 0;       // Lemke pivots
  double residual = 0;  // the LCP's dimensionless residual (sim/lcp.h LcpResidual)
  // Lemke failed on the exact LCP and succeeded with a tiny compliance on the Delassus block
  // (the residual above is still the exact problem's).
  bool regularised = false;
  // Lemke failed on the exact LCP, and the answer is that of the problem with the friction of
  // contacts on one line merged (docs/simulator.md, "Contacts on one line"); the status is then
  // kInaccurate unless that answer meets the exact problem's tolerance.
  bool lines_merged = false;
};

// The last step's LCP solution at each of its contacts, to guess this step's active set
// (sim/lcp.h LcpWarmStart) even when contacts have come or gone since: a contact of this step
// that lies where one of the last step's lay (within kSameContactDistance, normals within
// kSameContactNormalCos) takes over its basic unknowns (normal impulse, friction edges, slip
// multiplier); any other starts with all of them zero, i.e. open. Kept by the plant, one per
// simulated body and trial.
struct ContactWarmStart {
  struct Memo {
    Eigen::Vector3d p_H = Eigen::Vector3d::Zero();
    Eigen::Vector3d nhat_H = Eigen::Vector3d::Zero();
    bool normal = false;      // lambda_n basic
    bool slip = false;        // gamma basic
    int edge_count = 0;       // friction edges (0: frictionless contact)
    std::uint64_t edges = 0;  // bit j: edge j's beta basic (edge counts above 64: none kept)
  };
  std::vector<Memo> contacts;
  LcpWarmStart lcp;

  void Clear() {
    contacts.clear();
    lcp.Clear();
  }
};

// One step of length h > 0 from generalized velocity v (nv), with M's Cholesky factor (M
// nv x nv, symmetric positive definite), the free generalized impulse f_free = h (tau - c)
// (nv), and the contacts (any number; each J_point 3 x nv). Never throws: a failure is
// reported in `status` (and the velocities stay finite).
//
// `warm` (may be null) carries the LCP's active set from one step to the next (see
// ContactWarmStart): the plant that owns the steps keeps it, one per simulated body, so that a
// trial's result depends on its own history only, never on which thread ran it. A guess is
// accepted only as an exact solution of this step's LCP; it changes the step's cost, and at
// most which of several solutions a degenerate LCP gets.
ContactStepResult SolveContactStep(const Eigen::LLT<Eigen::MatrixXd>& M_llt,
                                   const Eigen::VectorXd& v, const Eigen::VectorXd& f_free,
                                   const std::vector<ContactJacobian>& contacts, double h,
                                   const ContactDynamicsOptions& options,
                                   ContactWarmStart* warm = nullptr);

// The unit friction-edge directions (3 x k) the step uses at a contact of normal nhat_H:
// planar (t, -t) with t = z x n; spatial k directions cos(2 pi j / k) t1 + sin(2 pi j / k) t2,
// where t1 is the world axis least aligned with n (first in x, y, z order on ties) projected
// onto the tangent plane and t2 = n x t1.
Eigen::Matrix3Xd FrictionEdges(const Eigen::Vector3d& nhat_H,
                               const ContactDynamicsOptions& options);

}  // namespace finemotion::sim
