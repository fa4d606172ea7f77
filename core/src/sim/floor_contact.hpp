// SPDX-License-Identifier: GPL-3.0-or-later
// Contacts between a robot body (a btCompoundShape of boxes) and the floor (a btStaticPlaneShape, z = 0).
//
// Bullet's own compound algorithm treats the floor like any other shape: each step it computes every child
// box's AABB, tests it against the floor's, and runs the general box-box clipper (dBoxBox2) for each child
// that overlaps. Against a half-space the exact contact set of a box is simply its corners below the floor,
// with the floor's normal and the corner's height as the signed distance; that is what this algorithm
// computes. Like Bullet's box-box clipper it adds points only where the box penetrates (adding corners that
// merely come within the contact-breaking distance tripled the contact rows and cost more solver time than
// the collision test saved); points already in a manifold stay until they separate beyond that distance. One
// persistent manifold per child box, as Bullet's compound algorithm keeps, so warm starting and the 4-point
// reduction of a manifold work exactly as before. No allocation after a child's first contact (its manifold
// comes from the dispatcher's pool and stays until the pair is removed, e.g. by Simulation::reset()).
//
// Internal to the simulator: Bullet types never leave core/src/sim.

#pragma once

#include <btBulletCollisionCommon.h>

namespace recolab::sim::detail {

// A box or cylinder whose lowest point is more than this above the floor has no contact with it (m): the
// quick test of the floor algorithm (floor_contact.cpp) and of the robot's own contacts (robot_contacts.cpp).
constexpr float kQuickTestMargin = 1e-5f;

// A cylinder's contact points with a floor (normal `up`, unit; height `level` along it), as ODE's
// cylinder-plane test gives them: for each end disc that reaches below the floor its deepest rim point;
// for a cylinder standing on an end (axis within 2.6 degrees of the normal) four rim points of the lower
// disc, at its depth. `centre` and `axis` (unit) are in the world; writes up to 4 points and their
// signed distances (≤ 0) and returns the count.
int cylinderFloorPoints(const btVector3& centre, const btVector3& axis, btScalar halfLength, btScalar radius,
                        const btVector3& up, btScalar level, btVector3 points[4], btScalar distances[4]);

// Registers the algorithm for (compound, static plane) pairs, both orders, on `dispatcher`. The create
// functions are stateless and static, so any number of dispatchers may share them.
void registerFloorContacts(btCollisionDispatcher& dispatcher);

}  // namespace recolab::sim::detail
