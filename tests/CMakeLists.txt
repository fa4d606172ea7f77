# SPDX-License-Identifier: GPL-3.0-or-later
# Tests mirror the sources: tests/core/<area>/*_test.cpp -> test_<area> (GoogleTest), one ctest entry per
# test case. Each core test binary is also built against the ASan+UBSan variant of the core (test_<area>_asan,
# ctest names prefixed "asan."). tests/widgets/*_test.cpp are Qt Test programs (one ctest entry each, run under
# Xvfb by the test command). tests/cli/*.sh are end-to-end checks of the command-line tools.
find_package(GTest REQUIRED)
include(GoogleTest)

set(RECOLAB_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR})

file(GLOB area_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/core/*)
foreach(dir IN LISTS area_dirs)
  if(NOT IS_DIRECTORY ${dir})
    continue()
  endif()
  get_filename_component(area ${dir} NAME)
  file(GLOB_RECURSE tests CONFIGURE_DEPENDS ${dir}/*_test.cpp)
  if(NOT tests)
    continue()
  endif()
  set(variants plain)
  if(RECOLAB_SANITIZER_TESTS)
    list(APPEND variants asan)
  endif()
  foreach(variant IN LISTS variants)
    if(variant STREQUAL "asan")
      set(suffix "_asan")
    else()
      set(suffix "")
    endif()
    set(exe test_${area}${suffix})
    add_executable(${exe} ${tests})
    target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/core/src)
    target_link_libraries(${exe} PRIVATE recolab_${area}${suffix} GTest::gtest GTest::gtest_main)
    target_compile_definitions(${exe} PRIVATE RECOLAB_TEST_DATA_DIR="${RECOLAB_TEST_DATA_DIR}"
                                              RECOLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    recolab_warnings(${exe})
    # The test programs themselves need no optimisation (the code they test is built optimised): -O1
    # halves their compile time, and under the sanitizers -O0 takes a third off -O1's (UBSan's checks cost
    # most at -O1).
    if(suffix STREQUAL "_asan")
      target_compile_options(${exe} PRIVATE -O0 -g1)
      recolab_unity(${exe})
    else()
      target_compile_options(${exe} PRIVATE -O1)
    endif()
    recolab_pch(tests${suffix} ${exe} HEADERS ${RECOLAB_PCH_CORE} <gtest/gtest.h>)
    if(suffix STREQUAL "_asan")
      set(prefix "asan.")
    else()
      set(prefix "")
    endif()
    gtest_discover_tests(${exe} TEST_PREFIX "${prefix}" DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS "core;${area}${suffix}" TIMEOUT 600)
  endforeach()
endforeach()

# Tests that check a loop allocates nothing count allocations with the replaced global operator new of
# support/allocation_counter.cpp (compiled into each such binary, its only replacement of operator new).
foreach(area brain learning)
  foreach(area_suffix "" "_asan")
    if(TARGET test_${area}${area_suffix})
      target_sources(test_${area}${area_suffix} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support/allocation_counter.cpp)
    endif()
  endforeach()
endforeach()

# Extra per-area test dependencies (an area's tests may use another area, e.g. sim tests use random robots).
if(TARGET test_evolution AND RECOLAB_WITH_MPI AND TARGET recolab_mpi)
  target_link_libraries(test_evolution PRIVATE recolab_mpi)
endif()

# The CAD export's assembly test compares part placement with the simulator's poses at t = 0.
foreach(area_suffix "" "_asan")
  if(TARGET test_export${area_suffix} AND TARGET recolab_sim${area_suffix})
    target_link_libraries(test_export${area_suffix} PRIVATE recolab_sim${area_suffix})
  endif()
endforeach()

# The run database's fault tests damage rows and pages of a database directly; its genomes are decoded
# with zlib directly too.
foreach(exe test_evolution test_evolution_asan)
  if(TARGET ${exe})
    target_link_libraries(${exe} PRIVATE SQLite::SQLite3 ZLIB::ZLIB)
  endif()
endforeach()

# The simulator's tests also check its Bullet-level pieces (e.g. the floor contacts) directly.
foreach(exe test_sim test_sim_asan)
  if(TARGET ${exe})
    target_include_directories(${exe} SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
    target_link_libraries(${exe} PRIVATE ${BULLET_LIBRARIES})
  endif()
endforeach()

# Command-line end-to-end tests: each script gets the CLI path and a scratch directory.
# House style: clang-format applied to every C++ file (tests/lint/format.sh).
add_test(NAME lint.format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lint/format.sh)
set_tests_properties(lint.format PROPERTIES LABELS "lint" ENVIRONMENT "RECOLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
# Static analysis: clang-tidy with .clang-tidy over core/, widgets/ and app/gui (tests/lint/clang-tidy.sh), on
# the compile commands of this build; it uses two processes.
add_test(NAME lint.clang-tidy COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lint/clang-tidy.sh)
# COST: ctest starts the costliest tests first (a clean tree has no timings of its own yet), so the long ones
# do not run on alone at the end; the figures are seconds on an idle two-core machine.
set_tests_properties(lint.clang-tidy PROPERTIES LABELS "lint" TIMEOUT 600 PROCESSORS 2 COST 80
                     ENVIRONMENT "RECOLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR};RECOLAB_BUILD_DIR=${PROJECT_BINARY_DIR};RECOLAB_TIDY_JOBS=2")
# Licence: every source file starts with its SPDX-License-Identifier line (tools/spdx-headers.sh).
add_test(NAME lint.spdx COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lint/spdx.sh)
set_tests_properties(lint.spdx PROPERTIES LABELS "lint" ENVIRONMENT "RECOLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script IN LISTS cli_tests)
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${script})
  set(cost 10)
  foreach(long mpi:50 study:50 evolve:45 reproduce:40 study-report:35 package:35 analysis:11 learn:10)
    string(REPLACE ":" ";" long "${long}")
    list(GET long 0 long_name)
    if(long_name STREQUAL name)
      list(GET long 1 cost)
    endif()
  endforeach()
  set_tests_properties(cli.${name} PROPERTIES LABELS "cli" TIMEOUT 900 COST ${cost}
    ENVIRONMENT "RECOLAB_CLI=$<TARGET_FILE:recolab-cli>;RECOLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR};RECOLAB_BUILD_DIR=${PROJECT_BINARY_DIR};RECOLAB_GUI=$<$<TARGET_EXISTS:recolab>:$<TARGET_FILE_DIR:recolab-cli>/recolab>")
endforeach()

if(RECOLAB_BUILD_GUI)
  file(GLOB widget_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/widgets/*_test.cpp)
  foreach(src IN LISTS widget_tests)
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # support/ (shared experiments)
    target_link_libraries(${name} PRIVATE recolab_widgets Qt6::Test)
    target_compile_definitions(${name} PRIVATE RECOLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    set_target_properties(${name} PROPERTIES AUTOMOC ON)
    recolab_warnings(${name})
    target_compile_options(${name} PRIVATE -O1)  # as the core tests: the code under test is built optimised
    recolab_pch(widget_tests ${name} HEADERS ${RECOLAB_PCH_CORE} ${RECOLAB_PCH_QT} <QtTest>)
    add_test(NAME widgets.${name} COMMAND ${name})
    # GUI tests assert responsiveness (event-loop latency): run them alone so other tests do not starve them.
    set_tests_properties(widgets.${name} PROPERTIES LABELS "gui" TIMEOUT 600 RUN_SERIAL TRUE
                         ENVIRONMENT "RECOLAB_CLI=$<TARGET_FILE:recolab-cli>")
  endforeach()
  # The 3D view's test is one program in two files: its tests of the view and the replay (view3d_test.cpp)
  # and of the printed-parts look and the videos.
  target_sources(view3d_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/widgets/view3d_test.hpp
                                     ${CMAKE_CURRENT_SOURCE_DIR}/widgets/view3d_test_printed_video.cpp)
endif()

# Fuzz tests (tests/fuzz): seeded mutations of every kind of input file, a few thousand per loader; each
# must load or be refused with recolab::Error.
add_executable(test_fuzz ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_test.cpp)
target_include_directories(test_fuzz PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_fuzz PRIVATE recolab_evolution GTest::gtest GTest::gtest_main)
target_compile_definitions(test_fuzz PRIVATE RECOLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
recolab_warnings(test_fuzz)
gtest_discover_tests(test_fuzz TEST_PREFIX "fuzz." DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS "fuzz" TIMEOUT 120)
