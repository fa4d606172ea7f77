// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file How the 3D view draws a robot's parts.

namespace recolab::widgets {

enum class PartLook {
  Boxes,         ///< the simulated boxes and cylinders (the default: fast, and what the physics sees)
  PrintedParts,  ///< each part's printed pieces as `recolab-cli export --stl` writes them (RoboGen's designs
                 ///< where RoboGen has one) and the bought servos; parts without printed pieces (rotators,
                 ///< wheels) stay their boxes. Parametric bars are ReCoLab's generated bar: the view never
                 ///< runs OpenSCAD.
};

}  // namespace recolab::widgets
