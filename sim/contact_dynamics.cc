#include "sim/contact_dynamics.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace finemotion::sim {
namespace {

// Relative compliances tried, in order, when Lemke fails on the exact problem (see the
// retry in SolveContactStep): from 1e-12 (invisible next to the 1e-9 residual tolerance) up
// to 1e-8 (still a sub-nanometre effect per step on the simulator's problems).
constexpr double kRegularisation[] = {1e-12, 1e-10, 1e-8};

// The friction-edge count FrictionEdges gives (planar: +-t).
int FrictionEdgeCount(const ContactDynamicsOptions& options) {
  return options.planar ? 2 : std::max(options.friction_edges, 3);
}

// cos and sin of 2 pi j / k, j < k, for the last k asked on this thread: every contact of
// every step asks for the same k, and its 2 k sines were a twentieth of a 3D contact step.
// The values are those the expression gives, so a table hit changes no bit.
struct EdgeAngles {
  int k = 0;
  std::vector<double> cos, sin;
};

const EdgeAngles& EdgeAnglesFor(int k) {
  thread_local EdgeAngles angles;
  if (angles.k != k) {
    angles.cos.resize(k);
    angles.sin.resize(k);
    for (int j = 0; j < k; ++j) {
      const double angle = 2 * std::numbers::pi * j / k;
      angles.cos[j] = std::cos(angle);
      angles.sin[j] = std::sin(angle);
    }
    angles.k = k;
  }
  return angles;
}

// Writes FrictionEdges(nhat_H, options) into `edges` (3 x FrictionEdgeCount(options)).
template <typename Out>
void WriteFrictionEdges(const Eigen::Vector3d& nhat_H, const ContactDynamicsOptions& options,
                        Out&& edges) {
  if (options.planar) {
    const Eigen::Vector3d t(-nhat_H.y(), nhat_H.x(), 0);
    edges.col(0) = t.normalized();
    edges.col(1) = -edges.col(0);
    return;
  }
  int axis = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(nhat_H(i)) < std::abs(nhat_H(axis))) axis = i;
  }
  const Eigen::Vector3d e = Eigen::Vector3d::Unit(axis);
  const Eigen::Vector3d t1 = (e - e.dot(nhat_H) * nhat_H).normalized();
  const Eigen::Vector3d t2 = nhat_H.cross(t1);
  const int k = FrictionEdgeCount(options);
  const EdgeAngles& angles = EdgeAnglesFor(k);
  for (int j = 0; j < k; ++j) edges.col(j) = angles.cos[j] * t1 + angles.sin[j] * t2;
}

// Scratch storage of SolveContactStep, one per thread and reused across calls (one call per
// simulator time step): an Eigen object keeps its allocation while its size stays the same,
// which it does over the many steps of one contact configuration.
struct ContactStepWorkspace {
  Eigen::Matrix3Xd edges;  // every contact's friction edges, side by side
  std::vector<int> edge_count, edge_offset, gamma_index;
  std::vector<int> separating_active;  // SeparatingSolution's slip multipliers
  Eigen::MatrixXd G, MinvG, A, L;
  Eigen::VectorXd q;
};

ContactStepWorkspace& ThreadWorkspace() {
  thread_local ContactStepWorkspace workspace;
  return workspace;
}

// Where a contact of this step finds the last step's: same place, same normal.
constexpr double kSameContactDistance = 1e-4;  // m: a step moves a contact by microns
constexpr double kSameContactNormalCos = 0.99;

// warm.lcp.active from warm.contacts for this step's contacts (the LCP layout of
// SolveContactStep: normals 0..m-1, then each contact's edges from m + edge_offset, then the
// slip multipliers from `first_gamma`).
void GuessActiveSet(const std::vector<ContactJacobian>& contacts,
                    const std::vector<int>& edge_count, const std::vector<int>& edge_offset,
                    const std::vector<int>& gamma_index, int first_gamma, ContactWarmStart& warm) {
  const int m = static_cast<int>(contacts.size());
  std::vector<int>& active = warm.lcp.active;
  active.clear();
  // Pass 1: normals, pass 2: edges, pass 3: multipliers, so that `active` comes out increasing.
  const auto memo_of = [&](int i) -> const ContactWarmStart::Memo* {
    const ContactWarmStart::Memo* best = nullptr;
    double best_distance = kSameContactDistance;
    for (const ContactWarmStart::Memo& memo : warm.contacts) {
      const double distance = (memo.p_H - contacts[i].p_H).norm();
      if (distance < best_distance && memo.nhat_H.dot(contacts[i].nhat_H) > kSameContactNormalCos &&
          memo.edge_count == edge_count[i]) {
        best = &memo;
        best_distance = distance;
      }
    }
    return best;
  };
  thread_local std::vector<const ContactWarmStart::Memo*> memos;
  memos.resize(m);
  for (int i = 0; i < m; ++i) {
    memos[i] = memo_of(i);
    if (memos[i] != nullptr && memos[i]->normal) active.push_back(i);
  }
  for (int i = 0; i < m; ++i) {
    if (memos[i] == nullptr) continue;
    for (int j = 0; j < edge_count[i] && j < 64; ++j) {
      if ((memos[i]->edges >> j) & 1) active.push_back(m + edge_offset[i] + j);
    }
  }
  for (int i = 0; i < m; ++i) {
    if (memos[i] != nullptr && memos[i]->slip && gamma_index[i] >= 0) {
      active.push_back(first_gamma + gamma_index[i]);
    }
  }
}

// warm.contacts from the solved active set (warm.lcp.active, increasing); cleared when the
// solve failed.
void RememberActiveSet(const std::vector<ContactJacobian>& contacts,
                       const std::vector<int>& edge_count, const std::vector<int>& edge_offset,
                       const std::vector<int>& gamma_index, int first_gamma, LcpStatus status,
                       ContactWarmStart& warm) {
  const int m = static_cast<int>(contacts.size());
  if (status != LcpStatus::kSolved) {
    warm.Clear();
    return;
  }
  warm.contacts.resize(m);
  for (int i = 0; i < m; ++i) {
    ContactWarmStart::Memo& memo = warm.contacts[i];
    memo.p_H = contacts[i].p_H;
    memo.nhat_H = contacts[i].nhat_H;
    memo.normal = memo.slip = false;
    memo.edge_count = edge_count[i];
    memo.edges = 0;
  }
  for (const int k : warm.lcp.active) {
    if (k < m) {
      warm.contacts[k].normal = true;
    } else if (k < first_gamma) {
      // The contact whose edge block holds k: the last one starting at or before it.
      const int e = k - m;
      int i = m - 1;
      while (i > 0 && (edge_count[i] == 0 || edge_offset[i] > e)) --i;
      const int j = e - edge_offset[i];
      if (j < 64) warm.contacts[i].edges |= std::uint64_t{1} << j;
    } else {
      for (int i = 0; i < m; ++i) {
        if (gamma_index[i] == k - first_gamma) warm.contacts[i].slip = true;
      }
    }
  }
}

// The step's LCP when every contact separates under the free velocity (each normal row's q,
// the normal speed plus phi / h, is at least zero): no impulse, lambda = beta = 0, and each
// contact's slip multiplier gamma_i its largest sliding speed against an edge, c max_j(-q_e),
// which puts its cone row (mu lambda - E' beta = 0) in complementarity and every edge row at
// or above zero. An exact solution in closed form, where Lemke's path runs through the edge
// rows of contacts on one wall, which are equal to within their lever arms' difference (a
// planar peg's two contacts on one side of the slot, 1e-6 m apart in x): the near-zero pivots
// there left Lemke with rounding for a column and a false ray, and the step with frictionless
// fallback impulses it counted as failed — the same zero impulses, found the hard way. Returns
// false when some contact closes (Lemke's problem).
bool SeparatingSolution(const Eigen::MatrixXd& L, const Eigen::VectorXd& q, int m,
                        const std::vector<int>& edge_count, const std::vector<int>& edge_offset,
                        const std::vector<int>& gamma_index, int first_gamma,
                        std::vector<int>& active, LcpResult& out) {
  if (m == 0 || q.head(m).minCoeff() < 0) return false;
  const int n = static_cast<int>(q.size());
  out.z = Eigen::VectorXd::Zero(n);
  active.clear();
  for (int i = 0; i < m; ++i) {
    if (gamma_index[i] < 0) continue;
    const int g = first_gamma + gamma_index[i];
    double speed = 0;  // max over the edges of -q_e: how fast the contact slides against them
    for (int j = 0; j < edge_count[i]; ++j) speed = std::max(speed, -q(m + edge_offset[i] + j));
    if (speed > 0) {
      out.z(g) = speed / L(m + edge_offset[i], g);  // L(e, g) = 1 / c on every edge of i
      active.push_back(g);
    }
  }
  out.w = L * out.z + q;
  out.pivots = 0;
  out.residual = LcpResidual(L, q, out.z);
  out.status = LcpStatus::kSolved;
  return true;
}

// Edge rows of two contacts this close, relative to the rows' size in the Delassus metric,
// belong to one line of contact (docs/simulator.md, "Contacts on one line").
constexpr double kSameLineRelTol = 1e-3;

// The LCP with the friction of contacts on one line merged, for the step whose exact LCP
// Lemke could not solve. Contacts i, j are on one line when they have the same friction and
// every friction edge of i has a Delassus row within kSameLineRelTol of j's: the same wall of
// the slot, their lever arms a fraction of a micrometre apart. Their friction impulses then
// act through the same generalized direction to within that difference, so only their sum
// is determined, and Lemke, pivoting on the difference, meets false rays. Merged, a line
// keeps every contact's normal impulse and gets one cone, sum of beta <= mu sum of lambda,
// acting through the average of its contacts' edge columns; the answer is split back in
// proportion to the normal impulses (equally when they vanish), each contact's slip
// multiplier the line's. Its residual on the exact problem is about the rows' relative
// difference (1e-5 in the rollouts that needed it), where the frictionless fallback drops
// friction altogether. Returns false when no two contacts share a line, or Lemke fails on the
// merged problem too; otherwise `z` is the answer in the exact problem's unknowns.
bool SolveLinesMerged(const Eigen::MatrixXd& L, const Eigen::VectorXd& q, int m,
                      const std::vector<int>& edge_count, const std::vector<int>& edge_offset,
                      const std::vector<int>& gamma_index, int first_gamma, double c,
                      const std::vector<ContactJacobian>& contacts, const LcpOptions& options,
                      Eigen::VectorXd& z, int& pivots) {
  // line[i]: the first contact of i's line.
  std::vector<int> line(m);
  bool any = false;
  for (int i = 0; i < m; ++i) {
    line[i] = i;
    if (edge_count[i] == 0) continue;
    for (int j = 0; j < i && line[i] == i; ++j) {
      if (line[j] != j || edge_count[j] != edge_count[i] || contacts[j].mu != contacts[i].mu) {
        continue;
      }
      bool same = true;
      for (int e = 0; e < edge_count[i] && same; ++e) {
        const auto ri = L.row(m + edge_offset[i] + e).head(first_gamma);
        const auto rj = L.row(m + edge_offset[j] + e).head(first_gamma);
        same = (ri - rj).norm() <= kSameLineRelTol * ri.norm();
      }
      if (same) line[i] = j, any = true;
    }
  }
  if (!any) return false;
  // The merged unknowns: every normal, then each line's edges, then each line's gamma.
  std::vector<int> line_edge(m, -1), line_gamma(m, -1), line_size(m, 0);
  int edges = 0, gammas = 0;
  for (int i = 0; i < m; ++i) {
    ++line_size[line[i]];
    if (line[i] == i && edge_count[i] > 0) line_edge[i] = edges, edges += edge_count[i];
    if (line[i] == i && gamma_index[i] >= 0) line_gamma[i] = gammas++;
  }
  const int k = m + edges, n = k + gammas;
  // T maps the merged impulses (normals, line edges) to the exact ones: a line's edge impulse
  // acts through the average of its contacts' edge columns.
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(first_gamma, k);
  for (int i = 0; i < m; ++i) {
    T(i, i) = 1;
    const int r = line[i];
    for (int e = 0; e < edge_count[i]; ++e) {
      T(m + edge_offset[i] + e, m + line_edge[r] + e) = 1.0 / line_size[r];
    }
  }
  Eigen::MatrixXd Lm = Eigen::MatrixXd::Zero(n, n);
  Lm.topLeftCorner(k, k) = T.transpose() * L.topLeftCorner(first_gamma, first_gamma) * T;
  Eigen::VectorXd qm = Eigen::VectorXd::Zero(n);
  qm.head(k) = T.transpose() * q.head(first_gamma);
  for (int i = 0; i < m; ++i) {
    const int r = line[i];
    if (line_gamma[r] < 0) continue;
    const int g = k + line_gamma[r];
    Lm(g, i) = contacts[i].mu / c;
    if (r != i) continue;
    for (int e = 0; e < edge_count[i]; ++e) {
      Lm(m + line_edge[i] + e, g) = 1.0 / c;
      Lm(g, m + line_edge[i] + e) = -1.0 / c;
    }
  }
  const LcpResult merged = SolveLcp(Lm, qm, options);
  pivots += merged.pivots;
  if (merged.status != LcpStatus::kSolved && merged.status != LcpStatus::kInaccurate) return false;
  z = Eigen::VectorXd::Zero(q.size());
  std::vector<double> line_normal(m, 0.0);
  for (int i = 0; i < m; ++i) z(i) = merged.z(i), line_normal[line[i]] += merged.z(i);
  for (int i = 0; i < m; ++i) {
    const int r = line[i];
    const double share = line_normal[r] > 0 ? merged.z(i) / line_normal[r] : 1.0 / line_size[r];
    for (int e = 0; e < edge_count[i]; ++e) {
      z(m + edge_offset[i] + e) = share * merged.z(m + line_edge[r] + e);
    }
    if (gamma_index[i] >= 0) z(first_gamma + gamma_index[i]) = merged.z(k + line_gamma[r]);
  }
  return true;
}

}  // namespace

std::string_view ToString(ContactSolveStatus status) {
  switch (status) {
    case ContactSolveStatus::kOk: return "ok";
    case ContactSolveStatus::kLcpFailed: return "lcp_failed";
    case ContactSolveStatus::kInaccurate: return "inaccurate";
    case ContactSolveStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

Eigen::Matrix3Xd FrictionEdges(const Eigen::Vector3d& nhat_H,
                               const ContactDynamicsOptions& options) {
  Eigen::Matrix3Xd edges(3, FrictionEdgeCount(options));
  WriteFrictionEdges(nhat_H, options, edges);
  return edges;
}

ContactStepResult SolveContactStep(const Eigen::LLT<Eigen::MatrixXd>& M_llt,
                                   const Eigen::VectorXd& v, const Eigen::VectorXd& f_free,
                                   const std::vector<ContactJacobian>& contacts, double h,
                                   const ContactDynamicsOptions& options, ContactWarmStart* warm) {
  ContactStepResult result;
  const int nv = static_cast<int>(v.size());
  const int m = static_cast<int>(contacts.size());
  result.impulses.assign(m, ContactImpulse());
  result.v_next = v.allFinite() ? v : Eigen::VectorXd::Zero(nv);
  bool valid = M_llt.info() == Eigen::Success && M_llt.rows() == nv && f_free.size() == nv &&
               f_free.allFinite() && v.allFinite() && std::isfinite(h) && h > 0;
  for (const ContactJacobian& c : contacts) {
    valid = valid && c.J_point.rows() == 3 && c.J_point.cols() == nv && c.J_point.allFinite() &&
            c.nhat_H.allFinite() && std::isfinite(c.phi) && std::isfinite(c.mu) && c.mu >= 0;
  }
  if (!valid) {
    result.status = ContactSolveStatus::kInvalidInput;
    result.lcp_status = LcpStatus::kInvalidInput;
    return result;
  }
  const Eigen::VectorXd v_free = v + M_llt.solve(f_free);
  result.v_next = v_free;
  if (m == 0) return result;

  // Columns of G = [N D]: the generalized directions of each normal and friction edge.
  ContactStepWorkspace& ws = ThreadWorkspace();
  std::vector<int>& edge_count = ws.edge_count;
  std::vector<int>& edge_offset = ws.edge_offset;
  std::vector<int>& gamma_index = ws.gamma_index;
  edge_count.assign(m, 0);
  edge_offset.assign(m, 0);
  gamma_index.assign(m, -1);
  int num_edges = 0, num_friction = 0;
  for (int i = 0; i < m; ++i) {
    if (contacts[i].mu > 0) {
      edge_count[i] = FrictionEdgeCount(options);
      gamma_index[i] = num_friction++;
    }
    edge_offset[i] = num_edges;
    num_edges += edge_count[i];
  }
  Eigen::Matrix3Xd& edges = ws.edges;
  edges.resize(3, num_edges);
  for (int i = 0; i < m; ++i) {
    if (edge_count[i] > 0) {
      WriteFrictionEdges(contacts[i].nhat_H, options,
                         edges.middleCols(edge_offset[i], edge_count[i]));
    }
  }
  const auto edge = [&](int i, int j) { return edges.col(edge_offset[i] + j); };
  Eigen::MatrixXd& G = ws.G;
  G.resize(nv, m + num_edges);
  for (int i = 0; i < m; ++i) {
    G.col(i) = contacts[i].J_point.transpose() * contacts[i].nhat_H;
    for (int j = 0; j < edge_count[i]; ++j) {
      G.col(m + edge_offset[i] + j) = contacts[i].J_point.transpose() * edge(i, j);
    }
  }
  Eigen::MatrixXd& MinvG = ws.MinvG;
  MinvG = M_llt.solve(G);
  Eigen::MatrixXd& A = ws.A;  // the Delassus matrix, symmetric PSD
  A.noalias() = G.transpose() * MinvG;

  // The cone rows and gamma columns are scaled by a mass c (gamma' = c gamma, cone row / c) so
  // that every unknown is an impulse and every w a velocity: the LCP's residual and tie rules
  // then compare like with like. A positive diagonal scaling keeps M copositive-plus.
  const double c = 1.0 / std::max(A.diagonal().maxCoeff(), std::numeric_limits<double>::min());
  const int n = m + num_edges + num_friction;
  Eigen::MatrixXd& L = ws.L;
  L.setZero(n, n);
  L.topLeftCorner(m + num_edges, m + num_edges) = A;
  Eigen::VectorXd& q = ws.q;
  q.setZero(n);
  q.head(m + num_edges) = G.transpose() * v_free;
  for (int i = 0; i < m; ++i) {
    q(i) += contacts[i].phi / h;
    if (gamma_index[i] < 0) continue;
    const int g = m + num_edges + gamma_index[i];
    L(g, i) = contacts[i].mu / c;
    for (int j = 0; j < edge_count[i]; ++j) {
      const int e = m + edge_offset[i] + j;
      L(e, g) = 1.0 / c;
      L(g, e) = -1.0 / c;
    }
  }
  result.lcp_size = n;

  if (!options.warm_start) warm = nullptr;
  LcpWarmStart* lcp_warm = nullptr;
  if (warm != nullptr) {
    GuessActiveSet(contacts, edge_count, edge_offset, gamma_index, m + num_edges, *warm);
    warm->lcp.n = n;
    lcp_warm = &warm->lcp;
  }
  LcpResult lcp;
  std::vector<int>& separating_active = ws.separating_active;
  if (SeparatingSolution(L, q, m, edge_count, edge_offset, gamma_index, m + num_edges,
                         separating_active, lcp) &&
      lcp.residual <= options.lcp.residual_tolerance) {
    if (lcp_warm != nullptr) lcp_warm->active = separating_active;  // increasing, as SolveLcp's
  } else {
    lcp = SolveLcp(L, q, options.lcp, lcp_warm);
  }
  if (warm != nullptr) {
    RememberActiveSet(contacts, edge_count, edge_offset, gamma_index, m + num_edges, lcp.status,
                      *warm);
  }
  result.pivots = lcp.pivots;
  // Near-duplicate contacts (a conforming fit reports several local extrema a fraction of a
  // millimetre apart) make the Delassus block nearly singular, and Lemke's pivots then lose
  // the tiny pivot elements to rounding (a false ray). A compliance eps I on that block, eps
  // a tiny fraction of its largest diagonal entry, makes it definite; the answer is then
  // judged by its residual on the original problem, so the regularisation cannot hide an
  // error: it changes impulses by about eps / diag, below the residual tolerance.
  for (const double eps : kRegularisation) {
    if (lcp.status == LcpStatus::kSolved) break;
    Eigen::MatrixXd L_eps = L;
    const double shift = eps * A.diagonal().maxCoeff();
    for (int i = 0; i < m + num_edges; ++i) L_eps(i, i) += shift;
    LcpResult retry = SolveLcp(L_eps, q, options.lcp);
    result.pivots += retry.pivots;
    if (retry.status != LcpStatus::kSolved && retry.status != LcpStatus::kInaccurate) continue;
    retry.w = L * retry.z + q;
    retry.residual = LcpResidual(L, q, retry.z);
    retry.status = retry.residual <= options.lcp.residual_tolerance ? LcpStatus::kSolved
                                                                    : LcpStatus::kInaccurate;
    if (lcp.status != LcpStatus::kInaccurate || retry.residual < lcp.residual) {
      lcp = std::move(retry);
      result.regularised = true;
    }
  }
  // Still not solved: merge the friction of contacts on one line (SolveLinesMerged), and keep
  // that answer when its residual on the exact problem beats what Lemke left.
  if (lcp.status != LcpStatus::kSolved) {
    Eigen::VectorXd z;
    if (SolveLinesMerged(L, q, m, edge_count, edge_offset, gamma_index, m + num_edges, c, contacts,
                         options.lcp, z, result.pivots)) {
      const double residual = LcpResidual(L, q, z);
      if (lcp.status != LcpStatus::kInaccurate || residual < lcp.residual) {
        lcp.z = z;
        lcp.w = L * z + q;
        lcp.residual = residual;
        lcp.status = residual <= options.lcp.residual_tolerance ? LcpStatus::kSolved
                                                                : LcpStatus::kInaccurate;
        result.lines_merged = true;
      }
    }
  }
  result.lcp_status = lcp.status;
  result.residual = lcp.residual;
  if (lcp.status != LcpStatus::kSolved && lcp.status != LcpStatus::kInaccurate) {
    // Last resort: the frictionless problem (the Delassus normal block, symmetric PSD, plus
    // the largest compliance above), so that the body at least does not pass through the
    // hole part. Reported as a failure all the same.
    result.status = ContactSolveStatus::kLcpFailed;
    Eigen::MatrixXd A_nn = A.topLeftCorner(m, m);
    A_nn.diagonal().array() += kRegularisation[2] * A.diagonal().maxCoeff();
    const LcpResult normal = SolveLcp(A_nn, q.head(m), options.lcp);
    result.pivots += normal.pivots;
    if (normal.status != LcpStatus::kSolved && normal.status != LcpStatus::kInaccurate) {
      return result;
    }
    result.v_next = v_free + MinvG.leftCols(m) * normal.z;
    for (int i = 0; i < m; ++i) {
      result.impulses[i].normal = normal.z(i);
      result.impulses[i].impulse_H = normal.z(i) * contacts[i].nhat_H;
    }
    return result;
  }
  result.status =
      lcp.status == LcpStatus::kSolved ? ContactSolveStatus::kOk : ContactSolveStatus::kInaccurate;
  const Eigen::VectorXd impulses = lcp.z.head(m + num_edges);
  result.v_next = v_free + MinvG * impulses;
  for (int i = 0; i < m; ++i) {
    ContactImpulse& out = result.impulses[i];
    out.normal = impulses(i);
    for (int j = 0; j < edge_count[i]; ++j) {
      out.tangential_H += impulses(m + edge_offset[i] + j) * edge(i, j);
    }
    out.impulse_H = out.normal * contacts[i].nhat_H + out.tangential_H;
    if (gamma_index[i] >= 0) out.slip_multiplier = lcp.z(m + num_edges + gamma_index[i]) / c;
  }
  return result;
}

}  // namespace finemotion::sim
