# SPDX-License-Identifier: GPL-3.0-or-later
# recolab-cli: git-style subcommands, one file each (app/cli/cmd_*.cpp), registered at static-init time.
file(GLOB RECOLAB_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(recolab-cli ${RECOLAB_CLI_SOURCES})
target_link_libraries(recolab-cli PRIVATE recolab::core)
if(TARGET recolab_mpi)
  target_link_libraries(recolab-cli PRIVATE recolab_mpi)
endif()
recolab_warnings(recolab-cli)
recolab_pch(cli recolab-cli)
install(TARGETS recolab-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(RECOLAB_BUILD_GUI)
  add_executable(recolab ${CMAKE_CURRENT_SOURCE_DIR}/gui/main.cpp)
  target_link_libraries(recolab PRIVATE recolab_widgets)
  recolab_warnings(recolab)
  install(TARGETS recolab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
