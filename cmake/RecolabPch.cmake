# SPDX-License-Identifier: GPL-3.0-or-later
# Precompiled headers (RECOLAB_PCH, on by default): the standard library, Eigen and nlohmann-json headers that
# nearly every core, command-line and test file includes, and for the Qt targets the Qt headers too. One
# header set is compiled per group of targets built with the same flags (the first target of the group makes
# it, the others reuse it), so a group pays for its headers once instead of once per file. GCC checks every
# reuse (-Winvalid-pch, an error with RECOLAB_WERROR), so a mismatch cannot go unnoticed.
#
# The headers are only ever added: every source still includes what it uses. The clang-tidy lint parses core's
# sources without them (tests/lint/clang-tidy.sh), and -DRECOLAB_PCH=OFF builds everything without them.

set(RECOLAB_PCH_STD <algorithm> <array> <chrono> <cmath> <cstdint> <cstdio> <filesystem> <functional> <iostream>
    <limits> <map> <memory> <optional> <set> <sstream> <string> <utility> <vector>)
set(RECOLAB_PCH_CORE ${RECOLAB_PCH_STD} <Eigen/Core> <Eigen/Geometry> <nlohmann/json.hpp>)
set(RECOLAB_PCH_QT <QtCore> <QtGui> <QtWidgets>)

# recolab_pch(GROUP target [HEADERS h...]): the first target named with GROUP compiles HEADERS (default: the
# core set) and later targets of the group reuse it.
function(recolab_pch group target)
  if(NOT RECOLAB_PCH)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "HEADERS" ${ARGN})
  if(NOT ARG_HEADERS)
    set(ARG_HEADERS ${RECOLAB_PCH_CORE})
  endif()
  get_property(owner GLOBAL PROPERTY RECOLAB_PCH_OWNER_${group})
  if(owner)
    target_precompile_headers(${target} REUSE_FROM ${owner})
  else()
    target_precompile_headers(${target} PRIVATE ${ARG_HEADERS})
    set_property(GLOBAL PROPERTY RECOLAB_PCH_OWNER_${group} ${target})
  endif()
endfunction()
