// SPDX-License-Identifier: GPL-3.0-or-later
// What each physics revision computed: the settings a run stored with an earlier revision had without
// naming them, and which revisions this build still computes exactly (docs/formats-rundb.md, the `meta`
// table's physics_revision). RunStore (evolution/run_store.cpp) reads every stored experiment through it; the
// determinism test's fingerprints of earlier revisions are computed through it too, so the two cannot
// disagree.

#pragma once

#include "recolab/common/json.hpp"
#include "recolab/sim/config.hpp"

namespace recolab::sim {

/// The last physics revision that built bodies with ReCoLab's own layouts (body::BodyModel::Recolab3).
inline constexpr int kLastRecolab3Revision = 3;

/// `sim` as a run stored with physics revision `revision` computed it: every setting the stored experiment's
/// "sim" object (`storedSim`; an empty object names nothing) does not name gets that revision's value;
/// `recolab3Bodies` for runs of revision 3 or earlier (RunStore::experiment also gives those their body
/// model).
void applyRevision(SimConfig& sim, const Json& storedSim, int revision, bool recolab3Bodies);

/// Whether this build still computes physics revision `revision` exactly for a run on `engine` (the
/// settings of that revision applied): the current revision and every earlier one it keeps, from 2 (the
/// bullet engine only) on.
bool revisionStillComputed(int revision, Engine engine);

}  // namespace recolab::sim
