# SPDX-License-Identifier: GPL-3.0-or-later
# The core: plain C++20, no Qt. One static library per area (core/src/<area>/*.cpp, public headers in
# core/include/recolab/<area>/), each linking only the areas it needs. recolab::core links them all.
#
# Each area is also built with ASan+UBSan (recolab_<area>_asan) when RECOLAB_SANITIZER_TESTS is on, so the
# sanitizer build of the tests runs in the same ctest invocation as the normal one.

set(RECOLAB_AREAS "")

function(recolab_add_area area)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_LIBS;PRIVATE_INCLUDES" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${area}/*.cpp)
  set(variants plain)
  if(RECOLAB_BUILD_TESTS AND RECOLAB_SANITIZER_TESTS)
    list(APPEND variants asan)
  endif()
  foreach(variant IN LISTS variants)
    if(variant STREQUAL "asan")
      set(suffix "_asan")
    else()
      set(suffix "")
    endif()
    set(name recolab_${area}${suffix})
    if(NOT sources)
      # An area whose code has not landed yet: an interface library keeps the dependency graph intact.
      add_library(${name} INTERFACE)
      target_include_directories(${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
      foreach(dep IN LISTS ARG_DEPS)
        target_link_libraries(${name} INTERFACE recolab_${dep}${suffix})
      endforeach()
      continue()
    endif()
    add_library(${name} STATIC ${sources})
    target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
    if(ARG_PRIVATE_INCLUDES)
      target_include_directories(${name} SYSTEM PRIVATE ${ARG_PRIVATE_INCLUDES})
    endif()
    foreach(dep IN LISTS ARG_DEPS)
      target_link_libraries(${name} PUBLIC recolab_${dep}${suffix})
    endforeach()
    target_link_libraries(${name} PRIVATE ${ARG_PRIVATE_LIBS})
    set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    recolab_warnings(${name})
    if(suffix STREQUAL "_asan")
      # -g1: line tables for ASan reports, a fraction of full debug information's compile time. The
      # optimisation level is the library's own: the tests built on it choose theirs (tests/CMakeLists.txt).
      target_compile_options(${name} PUBLIC ${RECOLAB_SANITIZER_FLAGS} PRIVATE -O1 -g1)
      recolab_unity(${name})
      target_link_options(${name} PUBLIC ${RECOLAB_SANITIZER_FLAGS})
    endif()
    recolab_pch(core${suffix} ${name})
  endforeach()
  set(RECOLAB_AREAS ${RECOLAB_AREAS} ${area} PARENT_SCOPE)
endfunction()

# common: errors, JSON helpers, RNG, data paths.
recolab_add_area(common)
foreach(suffix "" "_asan")
  if(TARGET recolab_common${suffix})
    target_link_libraries(recolab_common${suffix} PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
  endif()
endforeach()
# Only paths.cpp reads these, so a version bump recompiles one file. It is built without the precompiled
# headers, which GCC uses only where the command line defines the same macros as where they were made.
set_source_files_properties(src/common/paths.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON COMPILE_DEFINITIONS
  "RECOLAB_VERSION=\"${PROJECT_VERSION}\";RECOLAB_SOURCE_DATA_DIR=\"${PROJECT_SOURCE_DIR}\";RECOLAB_INSTALL_DATA_DIR=\"${CMAKE_INSTALL_PREFIX}/${RECOLAB_DATA_INSTALL_DIR}\"")

recolab_add_area(body     DEPS common)
recolab_add_area(brain    DEPS common body)
recolab_add_area(robot    DEPS body brain)
recolab_add_area(arena    DEPS common)
recolab_add_area(planning DEPS arena)
recolab_add_area(sim      DEPS robot arena PRIVATE_LIBS ${BULLET_LIBRARIES} PRIVATE_INCLUDES ${BULLET_INCLUDE_DIRS})
recolab_add_area(fitness  DEPS sim planning)
recolab_add_area(learning DEPS sim brain fitness)
recolab_add_area(evolution DEPS fitness learning robot PRIVATE_LIBS SQLite::SQLite3 TBB::tbb ZLIB::ZLIB)
recolab_add_area(export   DEPS robot PRIVATE_LIBS assimp::assimp)

# recolab::core: everything above, for the apps and widgets.
add_library(recolab_core INTERFACE)
foreach(area IN LISTS RECOLAB_AREAS)
  target_link_libraries(recolab_core INTERFACE recolab_${area})
endforeach()
add_library(recolab::core ALIAS recolab_core)

# The MPI executor is its own library so the rest of the core never needs MPI headers.
file(GLOB RECOLAB_MPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/mpi/*.cpp)
if(RECOLAB_WITH_MPI AND RECOLAB_MPI_SOURCES)
  add_library(recolab_mpi STATIC ${RECOLAB_MPI_SOURCES})
  target_include_directories(recolab_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(recolab_mpi PUBLIC recolab_evolution MPI::MPI_CXX)
  target_compile_definitions(recolab_mpi PUBLIC RECOLAB_HAVE_MPI=1)
  recolab_warnings(recolab_mpi)
endif()
