// SPDX-License-Identifier: GPL-3.0-or-later
#include "recolab/sim/revisions.hpp"

#include <string_view>

#include "recolab/sim/simulation.hpp"

namespace recolab::sim {

namespace {
// The last physics revision computed by Bullet's world alone, before ReCoLab's engine became the default;
// SimConfig's "bullet" engine reproduces it exactly.
constexpr int kLastBulletRevision = 2;
// Revision 4 swept the hinge rows and kept contact points in persistent manifolds.
constexpr int kLastSweptRevision = 4;
// Revision 5 solved contacts and friction on the free bodies around a direct hinge solve.
constexpr int kLastDirectRevision = 5;
// Revision 6 and earlier gave the "bullet" engine Bullet's own contact model (sim.bulletContacts "bullet").
constexpr int kLastBulletContactsRevision = 6;
// Revision 7 and earlier bounded the recolab engine's friction rows by their contacts' current normal
// impulses (sim.frictionBounds "coupled").
constexpr int kLastCoupledFrictionRevision = 7;
// Revision 8 and earlier placed the parts exactly (SimConfig::partPlacement "exact").
constexpr int kLastExactPlacementRevision = 8;
// Revision 9 and earlier solved the bullet engine's steps by sequential impulses (sim.bulletSolver
// "sequential").
constexpr int kLastSequentialBulletRevision = 9;
// Revision 9's "robogen" placement fell back to the exact layout for a body with a part more than 1 mm
// from it (sim.partPlacement "robogen-1mm").
constexpr int kCappedPlacementRevision = 9;
// Revision 10 and earlier coupled the articulated rows from their responses (sim.rowCouplings "responses").
constexpr int kLastResponsesRevision = 10;

bool names(const Json& object, std::string_view key) {
  return object.is_object() && object.contains(key);
}
}  // namespace

void applyRevision(SimConfig& s, const Json& storedSim, int revision, bool recolab3Bodies) {
  // Experiments stored before the engine was a setting (revision 2 and earlier) ran on Bullet's world;
  // revision 2's physics is exactly today's "bullet" engine, so such a run resumes unchanged.
  if (!names(storedSim, "engine") && revision <= kLastBulletRevision) s.engine = Engine::Bullet;
  // Revision 3 and earlier made one pass over the hinge rows per iteration and held no step.
  if (!names(storedSim, "jointIterations") && recolab3Bodies) s.jointIterations = 1;
  if (!names(storedSim, "holdSteps") && recolab3Bodies) s.holdSteps = 0;
  // Revision 4 and earlier swept the hinge rows and kept contact points from step to step; 5 solved the
  // hinges directly.
  if (!names(storedSim, "jointSolver") && revision <= kLastSweptRevision)
    s.jointSolver = JointSolver::Sweeps;
  else if (!names(storedSim, "jointSolver") && revision <= kLastDirectRevision)
    s.jointSolver = JointSolver::Direct;
  if (!names(storedSim, "contactPoints") && revision <= kLastSweptRevision)
    s.contactPoints = ContactPoints::Persistent;
  if (!names(storedSim, "acosTurnRate") && revision <= kLastSweptRevision) s.acosTurnRate = true;
  if (!names(storedSim, "bulletContacts") && revision <= kLastBulletContactsRevision)
    s.bulletContacts = BulletContacts::Bullet;
  if (!names(storedSim, "frictionBounds") && revision <= kLastCoupledFrictionRevision)
    s.frictionBounds = FrictionBounds::Coupled;
  if (!names(storedSim, "partPlacement") && revision <= kLastExactPlacementRevision)
    s.partPlacement = PartPlacement::Exact;
  // Revision 9's "robogen" placement kept every part within 1 mm of the exact layout ("robogen-1mm").
  if (revision == kCappedPlacementRevision && s.partPlacement == PartPlacement::Robogen)
    s.partPlacement = PartPlacement::RobogenCapped;
  if (!names(storedSim, "bulletSolver") && revision <= kLastSequentialBulletRevision)
    s.bulletSolver = BulletSolver::Sequential;
  if (!names(storedSim, "rowCouplings") && revision <= kLastResponsesRevision)
    s.rowCouplings = RowCouplings::Responses;
}

bool revisionStillComputed(int revision, Engine engine) {
  if (revision == kPhysicsRevision) return true;
  // Revision 2 is what the "bullet" engine still computes, bit for bit.
  if (revision == kLastBulletRevision) return engine == Engine::Bullet;
  // Revision 3: both engines for Recolab3 bodies with the stored solver settings; 4: the recolab engine with
  // swept hinges and persistent contact points; 5: with the direct joint solver; 6: both engines with the
  // bullet engine's own contact model; 7: the recolab engine with coupled friction bounds; 8: both engines
  // with exact part placement; 9: both with the bullet engine's sequential impulses and revision 9's
  // placement; 10: the recolab engine with the rows coupled from their responses (the bullet engine's
  // revision 10 is revision 11's).
  return revision >= kLastRecolab3Revision && revision < kPhysicsRevision;
}

}  // namespace recolab::sim
