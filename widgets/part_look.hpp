// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file How the 3D view draws a robot's parts.

namespace recolab::widgets {

enum class PartLook {
  Boxes,         ///< the simulated boxes and cylinders (the default: fast, and what the physics sees)
  PrintedParts,  ///< each part's printed pieces as `recolab-cli export --stl` writes them (RoboGen's designs
                 ///< where RoboGen has one, ReCoLab's generated pieces elsewhere, e.g. the rotators) and
                 ///< the bought servos; a part without printed pieces stays its boxes. Parametric bars are
                 ///< ReCoLab's generated bar: the view never runs OpenSCAD.
};

}  // namespace recolab::widgets
