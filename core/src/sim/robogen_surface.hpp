// SPDX-License-Identifier: GPL-3.0-or-later
// RoboGen's contact surface and joint error reduction (lis-epfl/robogen, utils/RobogenCollision.cpp and
// src/Simulator.cpp on ODE), the one home of these numbers for both engines. Internal to the simulator.

#pragma once

namespace recolab::sim::detail::robogen {

inline constexpr float kSoftErp = 0.96f;  ///< ODE's soft_erp on every contact point
inline constexpr float kSoftCfm = 0.01f;  ///< ODE's soft_cfm, ODE units: m/(N·s) per step
inline constexpr float kSlip = 0.01f;     ///< ODE's slip1 and slip2 (force-dependent slip)
inline constexpr float kJointErp = 0.1f;  ///< dWorldSetERP

}  // namespace recolab::sim::detail::robogen
