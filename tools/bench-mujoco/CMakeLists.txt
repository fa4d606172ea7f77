# SPDX-License-Identifier: GPL-3.0-or-later
# recolab-bench-mujoco: ReCoLab's own engine (recolab) against MuJoCo (README.md). Built only with
# -DRECOLAB_WITH_MUJOCO=ON where MuJoCo is installed (Debian: libmujoco-dev); not installed or packaged.
# The MJCF generator (mjcf.cpp) needs no MuJoCo: its test is part of the normal suite.
if(RECOLAB_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(test_bench_mjcf mjcf.cpp mjcf_test.cpp)
  target_include_directories(test_bench_mjcf PRIVATE ${PROJECT_SOURCE_DIR}/core/src ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(test_bench_mjcf PRIVATE recolab_sim GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_bench_mjcf PRIVATE RECOLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  recolab_warnings(test_bench_mjcf)
  gtest_discover_tests(test_bench_mjcf DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "core;bench" TIMEOUT 120)
endif()

if(NOT RECOLAB_WITH_MUJOCO)
  return()
endif()
find_package(mujoco CONFIG)
if(NOT mujoco_FOUND)
  message(WARNING "MuJoCo not found (Debian: libmujoco-dev): recolab-bench-mujoco is not built")
  return()
endif()

# Debian 12's mujoco config (2.2.2) lists /usr/include/libqhull_r/, which exists only with libqhull-dev and
# which MuJoCo's public headers do not need: keep only the include directories that exist.
get_target_property(_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(_mujoco_kept "")
foreach(_dir IN LISTS _mujoco_includes)
  if(EXISTS "${_dir}")
    list(APPEND _mujoco_kept "${_dir}")
  endif()
endforeach()
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_mujoco_kept}")

add_executable(recolab-bench-mujoco main.cpp mjcf.cpp mujoco_robot.cpp)
target_link_libraries(recolab-bench-mujoco PRIVATE recolab_sim mujoco::mujoco)
# The simulator's physics model and ray casts (core/src/sim) and the benchmarks' reference robots (app/cli).
target_include_directories(recolab-bench-mujoco PRIVATE ${PROJECT_SOURCE_DIR}/core/src ${PROJECT_SOURCE_DIR}/app/cli)
target_compile_definitions(recolab-bench-mujoco PRIVATE RECOLAB_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
recolab_warnings(recolab-bench-mujoco)
