// SPDX-License-Identifier: GPL-3.0-or-later
// RoboGen's BodyVerifier self-intersection check for a robot given as a JSON robot message.
//
// robogen-file-viewer does not verify .json robots, and RoboGen's BodyVerifier::verify takes a
// RobotRepresentation (built only from .txt files or by evolution). This tool repeats BodyVerifier.cpp's
// logic (lis-epfl/robogen 8b710b9) on the message: build the Robot in a gravity-free ODE world, collide
// every pair of geoms not joined by a joint, and drop pairs whose parts are parent and child. Built and
// run by tools/robogen-record.sh against the RoboGen build (librobogen.a); not part of ReCoLab's build.
//
//   robogen-verify-body ROBOT.json  ->  "ok" (exit 0) | "self-intersection A B" lines (exit 1) | exit 2
#include <ode/ode.h>

#include <boost/shared_ptr.hpp>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "Robot.h"
#include "evolution/representation/RobotRepresentation.h"
#include "model/Model.h"
#include "robogen.pb.h"

using namespace robogen;

namespace {
struct Data {
  std::vector<std::pair<dBodyID, dBodyID> > offending;
  std::vector<dGeomID> cylinders;
};

void callback(void* data, dGeomID o1, dGeomID o2) {  // = BodyVerifier::collisionCallback
  Data* d = (Data*)data;
  const int MAX_CONTACTS = 32;
  dBodyID b1 = dGeomGetBody(o1);
  dBodyID b2 = dGeomGetBody(o2);
  if (b1 && b2 && dAreConnectedExcluding(b1, b2, dJointTypeContact)) return;
  dContact contact[MAX_CONTACTS];
  for (int i = 0; i < MAX_CONTACTS; i++) contact[i].surface.mode = 0;
  if (dGeomGetClass(o1) == dCylinderClass && dGeomGetClass(o2) == dCylinderClass) {
    d->cylinders.push_back(o1);
    d->cylinders.push_back(o2);
  }
  if (dCollide(o1, o2, MAX_CONTACTS, &contact[0].geom, sizeof(dContact)) != 0)
    d->offending.push_back(std::make_pair(b1, b2));
}
}  // namespace

int main(int argc, char* argv[]) {
  if (argc != 2) {
    std::cerr << "usage: " << argv[0] << " ROBOT.json" << std::endl;
    return 2;
  }
  robogenMessage::Robot msg;
  try {
    if (!RobotRepresentation::createRobotMessageFromFile(msg, argv[1])) return 2;
  } catch (std::exception& e) {
    std::cerr << "cannot read " << argv[1] << ": " << e.what() << std::endl;
    return 2;
  }
  std::set<std::pair<std::string, std::string> > family;
  for (int i = 0; i < msg.body().connection_size(); ++i) {
    const robogenMessage::BodyConnection& c = msg.body().connection(i);
    family.insert(std::make_pair(c.src(), c.dest()));
    family.insert(std::make_pair(c.dest(), c.src()));
  }
  dInitODE();
  dWorldID world = dWorldCreate();
  dWorldSetGravity(world, 0, 0, 0);
  dSpaceID space = dHashSpaceCreate(0);
  int rc = 0;
  {
    boost::shared_ptr<Robot> robot(new Robot);
    if (!robot->init(world, space, msg, false, true)) {
      std::cout << "init-failed" << std::endl;
      rc = 2;
    } else {
      std::map<dBodyID, std::string> partOf;
      std::vector<boost::shared_ptr<Model> > parts = robot->getBodyParts();
      for (unsigned int i = 0; i < parts.size(); ++i) {
        std::vector<boost::shared_ptr<SimpleBody> > b = parts[i]->getBodies();
        for (unsigned int j = 0; j < b.size(); ++j) partOf[b[j]->getBody()] = parts[i]->getId();
      }
      Data d;
      dSpaceCollide(space, &d, callback);
      bool cylinderPass = false;
      for (int pass = 0; pass < 2 && rc == 0; ++pass) {
        for (unsigned int i = 0; i < d.offending.size(); ++i) {
          std::string a = partOf[d.offending[i].first], b = partOf[d.offending[i].second];
          if (family.count(std::make_pair(a, b))) continue;
          std::cout << "self-intersection " << a << " " << b << (cylinderPass ? " (wheel)" : "") << std::endl;
          rc = 1;
        }
        // BodyVerifier: with no offender, grow cylinders by WHEEL_SEPARATION (0.001) and retry;
        // in that pass every colliding pair counts (upstream does not filter parent/child there)
        if (rc == 0 && !d.cylinders.empty() && pass == 0) {
          for (unsigned int i = 0; i < d.cylinders.size(); ++i) {
            dReal r, l;
            dGeomCylinderGetParams(d.cylinders[i], &r, &l);
            dGeomCylinderSetParams(d.cylinders[i], r + 0.001, l);
          }
          d.offending.clear();
          dSpaceCollide(space, &d, callback);
          cylinderPass = true;
          family.clear();
        } else {
          break;
        }
      }
      if (rc == 0) std::cout << "ok" << std::endl;
    }
  }
  dSpaceDestroy(space);
  dWorldDestroy(world);
  dCloseODE();
  return rc;
}
