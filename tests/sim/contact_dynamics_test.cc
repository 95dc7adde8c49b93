// The contact step on closed forms: a point mass on the ground under a horizontal push sticks
// exactly below mu m g and slides with the Coulomb force above it; an approaching contact
// stops exactly at the surface; and on random plants every answer is complementary and
// inside the friction cone.

#include "sim/contact_dynamics.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "tests/support/sample_scale.h"

namespace finemotion::sim {
namespace {

// Closed forms of a few products of O(1) numbers after an LCP solve polished to ~1e-15.
constexpr double kClosedFormTol = 1e-12;
constexpr double kMass = 2.0;      // kg
constexpr double kGravity = 9.81;  // m/s^2
constexpr double kStep = 1e-3;     // s
constexpr double kMu = 0.5;

// A point mass (nv = 3, v = its velocity) on the ground z = 0: one contact at the origin.
struct PointMass {
  Eigen::LLT<Eigen::MatrixXd> llt{kMass * Eigen::MatrixXd::Identity(3, 3)};
  std::vector<ContactJacobian> Contacts(double phi) const {
    ContactJacobian c;
    c.nhat_H = Eigen::Vector3d::UnitZ();
    c.J_point = Eigen::MatrixXd::Identity(3, 3);
    c.mu = kMu;
    c.phi = phi;
    return {c};
  }
  ContactStepResult Step(const Eigen::Vector3d& v, const Eigen::Vector3d& push, double phi,
                         int edges = 8) const {
    ContactDynamicsOptions options;
    options.friction_edges = edges;
    const Eigen::Vector3d f = kStep * (push + Eigen::Vector3d(0, 0, -kMass * kGravity));
    return SolveContactStep(llt, v, f, Contacts(phi), kStep, options);
  }
};

TEST(ContactDynamics, PushBelowCoulombLimitSticksExactly) {
  const PointMass body;
  // Along an edge of the 8-edge cone the full mu m g is available; between two edges
  // cos(pi / 8) of it. Both below the limit: no slip at all.
  for (const double angle : {0.0, std::numbers::pi / 8}) {
    const double limit = kMu * kMass * kGravity * (angle == 0 ? 1 : std::cos(std::numbers::pi / 8));
    const Eigen::Vector3d push =
        0.999 * limit * Eigen::Vector3d(std::cos(angle), std::sin(angle), 0);
    const ContactStepResult r = body.Step(Eigen::Vector3d::Zero(), push, 0);
    ASSERT_EQ(r.status, ContactSolveStatus::kOk);
    EXPECT_LT(r.v_next.cwiseAbs().maxCoeff(), kClosedFormTol) << "angle " << angle;
    EXPECT_NEAR(r.impulses[0].normal, kStep * kMass * kGravity, kClosedFormTol);
    EXPECT_LT((r.impulses[0].tangential_H + kStep * push).norm(), kClosedFormTol);
  }
}

TEST(ContactDynamics, PushAboveCoulombLimitSlidesWithCoulombForce) {
  const PointMass body;
  const double limit = kMu * kMass * kGravity;
  const Eigen::Vector3d push(1.5 * limit, 0, 0);
  const Eigen::Vector3d v(0.1, 0, 0);
  const ContactStepResult r = body.Step(v, push, 0);
  ASSERT_EQ(r.status, ContactSolveStatus::kOk);
  EXPECT_NEAR(r.v_next.x(), 0.1 + kStep * (push.x() - limit) / kMass, kClosedFormTol);
  EXPECT_NEAR(r.v_next.y(), 0, kClosedFormTol);
  EXPECT_NEAR(r.v_next.z(), 0, kClosedFormTol);
  EXPECT_NEAR(r.impulses[0].tangential_H.x(), -kStep * limit, kClosedFormTol);
  EXPECT_NEAR(r.impulses[0].slip_multiplier, r.v_next.x(), kClosedFormTol);
}

TEST(ContactDynamics, PlanarConeHasTwoEdgesAndTheExactLimit) {
  // The same point mass in the x-y plane (y up): contact normal +y, edges +-x.
  const Eigen::LLT<Eigen::MatrixXd> llt(kMass * Eigen::MatrixXd::Identity(2, 2));
  ContactJacobian c;
  c.nhat_H = Eigen::Vector3d::UnitY();
  c.J_point = Eigen::MatrixXd::Zero(3, 2);
  c.J_point.topRows(2).setIdentity();
  c.mu = kMu;
  ContactDynamicsOptions options;
  options.planar = true;
  EXPECT_EQ(FrictionEdges(c.nhat_H, options).cols(), 2);
  const double limit = kMu * kMass * kGravity;
  for (const double factor : {0.999, 1.001}) {
    const Eigen::Vector2d f = kStep * Eigen::Vector2d(factor * limit, -kMass * kGravity);
    const ContactStepResult r =
        SolveContactStep(llt, Eigen::Vector2d::Zero(), f, {c}, kStep, options);
    ASSERT_EQ(r.status, ContactSolveStatus::kOk);
    EXPECT_NEAR(r.v_next.x(), factor < 1 ? 0 : kStep * (factor - 1) * limit / kMass,
                kClosedFormTol);
    EXPECT_NEAR(r.v_next.y(), 0, kClosedFormTol);
    EXPECT_EQ(r.lcp_size, 4);
  }
}

TEST(ContactDynamics, ApproachingContactStopsAtTheSurface) {
  const PointMass body;
  const double phi = 2e-4;  // m
  // Fast enough to cross the gap in the step: arrives exactly (v+ = -phi / h).
  const ContactStepResult hit = body.Step(Eigen::Vector3d(0, 0, -1), Eigen::Vector3d::Zero(), phi);
  ASSERT_EQ(hit.status, ContactSolveStatus::kOk);
  EXPECT_NEAR(hit.v_next.z(), -phi / kStep, kClosedFormTol);
  EXPECT_GT(hit.impulses[0].normal, 0);
  // Too slow to reach it: no impulse, the free velocity.
  const ContactStepResult miss =
      body.Step(Eigen::Vector3d(0, 0, -0.1), Eigen::Vector3d::Zero(), phi);
  EXPECT_EQ(miss.impulses[0].normal, 0);
  EXPECT_NEAR(miss.v_next.z(), -0.1 - kStep * kGravity, kClosedFormTol);
}

TEST(ContactDynamics, FailedSolveFallsBackToFrictionlessContact) {
  // Two pivots are enough for the one-contact normal problem, not for the 10-unknown problem
  // with friction: the step fails, but the body still stops at the surface.
  const PointMass body;
  ContactDynamicsOptions options;
  options.lcp.max_pivots_base = 2;
  options.lcp.max_pivots_per_unknown = 0;
  const double phi = 2e-4;
  const Eigen::Vector3d f(0, 0, -kStep * kMass * kGravity);
  const ContactStepResult r = SolveContactStep(body.llt, Eigen::Vector3d(0.5, 0, -1), f,
                                               body.Contacts(phi), kStep, options);
  EXPECT_EQ(r.status, ContactSolveStatus::kLcpFailed);
  EXPECT_EQ(r.lcp_status, LcpStatus::kPivotLimit);
  // The fallback carries a compliance of 1e-8 of the Delassus diagonal: it stops the
  // 0.8 m/s velocity change short by that fraction.
  constexpr double kComplianceTol = 2e-8;  // m/s
  EXPECT_NEAR(r.v_next.z(), -phi / kStep, kComplianceTol);
  EXPECT_NEAR(r.v_next.x(), 0.5, kClosedFormTol);  // no friction in the fallback
  EXPECT_GT(r.impulses[0].normal, 0);
  EXPECT_EQ(r.impulses[0].tangential_H, Eigen::Vector3d::Zero());
}

// Two contacts on one wall of a slot, a planar peg sliding down it while its free motion
// separates from both: the answer is no impulse at all, each contact's slip multiplier its
// sliding speed. The two contacts' friction rows differ only by their lever arms' difference
// (0.75 µm in x here, as a rollout's contact model reports them), and Lemke's path through them
// pivoted on that difference and ended in a false ray, counted as a failed step; the step now
// solves this case in closed form.
TEST(ContactDynamics, SeparatingContactsOnOneWallSlideFreelyInClosedForm) {
  const double m = 0.2, I = 6.67e-5;  // kg, kg m² (the planar peg of the shipped tasks)
  Eigen::MatrixXd M = Eigen::Vector3d(m, m, I).asDiagonal();
  const Eigen::LLT<Eigen::MatrixXd> llt(M);
  // Body frame at the peg's centre of mass; both contacts on the wall x = 0.01 m to its right.
  auto contact = [](const Eigen::Vector3d& r, const Eigen::Vector3d& n, double phi) {
    ContactJacobian c;
    c.p_H = r;
    c.nhat_H = n.normalized();
    c.J_point = Eigen::MatrixXd::Zero(3, 3);
    c.J_point(0, 0) = c.J_point(1, 1) = 1;
    c.J_point(0, 2) = -r.y();  // v + ω × r, planar
    c.J_point(1, 2) = r.x();
    c.mu = 0.3;
    c.phi = phi;
    return c;
  };
  const std::vector<ContactJacobian> contacts = {
      contact(Eigen::Vector3d(0.0100060922, 0.013, 0), Eigen::Vector3d(-1, -4.4e-5, 0), 1.39e-5),
      contact(Eigen::Vector3d(0.0100068397, -0.004, 0), Eigen::Vector3d(-1, 0, 0), 1.32e-5)};
  ContactDynamicsOptions options;
  options.planar = true;
  const double h = 5e-4;
  const Eigen::Vector3d v(-0.01, -0.0128, 0.002);  // m/s, m/s, rad/s: sliding down, drifting off
  const Eigen::Vector3d f = h * Eigen::Vector3d(0, -m * kGravity, 0);
  const ContactStepResult r = SolveContactStep(llt, v, f, contacts, h, options);
  ASSERT_EQ(r.status, ContactSolveStatus::kOk);
  EXPECT_EQ(r.pivots, 0);
  const Eigen::Vector3d v_free = v + llt.solve(f);
  EXPECT_EQ(r.v_next, v_free);
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    EXPECT_EQ(r.impulses[i].normal, 0);
    EXPECT_EQ(r.impulses[i].tangential_H, Eigen::Vector3d::Zero());
    const Eigen::Vector3d n = contacts[i].nhat_H;
    const Eigen::Vector3d u = contacts[i].J_point * v_free;  // the point's velocity
    ASSERT_GT(n.dot(u) + contacts[i].phi / h, 0) << "the case must separate";
    const double sliding = (u - n.dot(u) * n).norm();
    EXPECT_NEAR(r.impulses[i].slip_multiplier, sliding, kClosedFormTol);
  }
}

TEST(ContactDynamics, InvalidInputIsReportedNotThrown) {
  const PointMass body;
  std::vector<ContactJacobian> contacts = body.Contacts(0);
  contacts[0].phi = std::numeric_limits<double>::quiet_NaN();
  const ContactStepResult r =
      SolveContactStep(body.llt, Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero(), contacts, kStep,
                       ContactDynamicsOptions());
  EXPECT_EQ(r.status, ContactSolveStatus::kInvalidInput);
  EXPECT_TRUE(r.v_next.allFinite());
  EXPECT_EQ(r.impulses[0].normal, 0);
}

TEST(ContactDynamics, RandomPlantsGiveComplementaryImpulsesInsideTheCone) {
  // A random 6-DOF plant with 1-5 random contacts: the physical conditions the LCP encodes,
  // checked on its answer.
  constexpr double kConeTol = 1e-12;    // N s, rounding relative to impulses of ~1e-2 N s
  constexpr double kGapRateTol = 1e-9;  // m/s: phi / h ~ 1 m/s and v ~ 1 m/s, times 1e-9
  std::mt19937_64 rng(21);
  std::normal_distribution<double> normal(0, 1);
  std::uniform_int_distribution<int> count(1, 5);
  std::uniform_real_distribution<double> gap(-1e-5, 1e-3), mu(0, 1);
  auto random_vector = [&](int n) {
    Eigen::VectorXd x(n);
    for (int i = 0; i < n; ++i) x(i) = normal(rng);
    return x;
  };
  for (int trial = 0; trial < test_support::Samples(500); ++trial) {
    Eigen::MatrixXd A(6, 6);
    for (int j = 0; j < 6; ++j) A.col(j) = random_vector(6);
    const Eigen::MatrixXd M = A * A.transpose() + 0.5 * Eigen::MatrixXd::Identity(6, 6);
    const Eigen::LLT<Eigen::MatrixXd> llt(M);
    std::vector<ContactJacobian> contacts(count(rng));
    for (ContactJacobian& c : contacts) {
      c.nhat_H = Eigen::Vector3d(random_vector(3)).normalized();
      c.J_point = Eigen::MatrixXd(3, 6);
      for (int j = 0; j < 6; ++j) c.J_point.col(j) = random_vector(3);
      c.mu = mu(rng);
      c.phi = gap(rng);
    }
    const Eigen::VectorXd v = random_vector(6);
    const Eigen::VectorXd f = 0.01 * random_vector(6);
    const ContactStepResult r =
        SolveContactStep(llt, v, f, contacts, kStep, ContactDynamicsOptions());
    ASSERT_EQ(r.status, ContactSolveStatus::kOk)
        << "trial " << trial << " residual " << r.residual << " reg " << r.regularised << " lcp "
        << ToString(r.lcp_status);
    // Momentum balance reproduces v+ from the impulses.
    Eigen::VectorXd p = M * v + f;
    for (size_t i = 0; i < contacts.size(); ++i) {
      p += contacts[i].J_point.transpose() * r.impulses[i].impulse_H;
    }
    EXPECT_LT((M * r.v_next - p).cwiseAbs().maxCoeff(), 1e-9 * (1 + p.cwiseAbs().maxCoeff()));
    for (size_t i = 0; i < contacts.size(); ++i) {
      const ContactImpulse& imp = r.impulses[i];
      const double gap_rate =
          contacts[i].nhat_H.dot(contacts[i].J_point * r.v_next) + contacts[i].phi / kStep;
      EXPECT_GE(imp.normal, 0);
      EXPECT_GE(gap_rate, -kGapRateTol) << "trial " << trial;
      if (imp.normal > kConeTol) {
        EXPECT_LT(std::abs(gap_rate), kGapRateTol) << "trial " << trial;
      }
      EXPECT_LE(imp.tangential_H.norm(), contacts[i].mu * imp.normal + kConeTol)
          << "trial " << trial;
      EXPECT_LT(std::abs(imp.tangential_H.dot(contacts[i].nhat_H)), kConeTol);
    }
  }
}

}  // namespace
}  // namespace finemotion::sim
