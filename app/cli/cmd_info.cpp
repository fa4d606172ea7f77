// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-cli info: where ReCoLab looks for its data.

#include <iostream>

#include "cli.hpp"
#include "recolab/common/paths.hpp"

namespace recolab::cli {
namespace {

int runInfo(Args& args) {
  args.finish();
  std::cout << "ReCoLab " << version() << "\ndata directories (searched in order):\n";
  for (const auto& d : dataDirectories()) std::cout << "  " << d.string() << "\n";
  std::cout << "user data: " << userDataDirectory().string() << "\n";
  return 0;
}

const bool kInfoRegistered =
    registerCommand({"info", "print the version and data directories",
                     "usage: recolab-cli info\n\nPrints the version and where shipped "
                     "arenas, presets and examples are looked up.\n",
                     runInfo});
}  // namespace
}  // namespace recolab::cli
