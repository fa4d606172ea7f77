# SPDX-License-Identifier: GPL-3.0-or-later
# Installation of shipped data, desktop integration, man pages, licence, and the Debian package (cpack -G DEB).

install(DIRECTORY ${PROJECT_SOURCE_DIR}/arenas ${PROJECT_SOURCE_DIR}/presets ${PROJECT_SOURCE_DIR}/examples
                  ${PROJECT_SOURCE_DIR}/studies
        DESTINATION ${RECOLAB_DATA_INSTALL_DIR})
# RoboGen's print designs for `recolab-cli export --stl` (dataFile("resources/robogen-parts/...")).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/resources/robogen-parts DESTINATION ${RECOLAB_DATA_INSTALL_DIR}/resources)
# The documentation, which the workbench's Help menu shows (dataFile("docs/guide.md")), with its figures and
# the committed study reports.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs DESTINATION ${RECOLAB_DATA_INSTALL_DIR}
        FILES_MATCHING PATTERN "*.md" PATTERN "*.png" PATTERN "*.svg")
# `recolab-cli study report` runs this script (dataFile("tools/study-report.py")), which imports the modules in
# study_report/ beside it.
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/study-report.py DESTINATION ${RECOLAB_DATA_INSTALL_DIR}/tools)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/tools/study_report DESTINATION ${RECOLAB_DATA_INSTALL_DIR}/tools
        FILES_MATCHING PATTERN "*.py")
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/recolab.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES ${PROJECT_SOURCE_DIR}/resources/recolab.svg
        DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/slurm/recolab.sbatch DESTINATION ${RECOLAB_DATA_INSTALL_DIR}/slurm OPTIONAL)

# Desktop integration: the MIME types ReCoLab owns (run databases, experiments) and the AppStream metainfo.
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/recolab-mime.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/mime/packages
        RENAME recolab.xml)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/org.recolab.ReCoLab.metainfo.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
# Licence and copyright, where Debian keeps them.
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/copyright DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/recolab)

# Man pages written from each program's own --help (packaging/manpage.py: the overview and every command's
# help for recolab-cli, Qt's help for recolab), so they never drift from the code.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  set(man_dir ${CMAKE_CURRENT_BINARY_DIR}/man)
  set(man_pages "")
  foreach(prog recolab-cli recolab)
    if(NOT TARGET ${prog})
      continue()
    endif()
    if(prog STREQUAL "recolab")
      set(kind gui)
    else()
      set(kind cli)
    endif()
    add_custom_command(OUTPUT ${man_dir}/${prog}.1.gz
      COMMAND ${CMAKE_COMMAND} -E make_directory ${man_dir}
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/manpage.py ${kind} $<TARGET_FILE:${prog}>
              ${man_dir}/${prog}.1
      COMMAND gzip -9nf ${man_dir}/${prog}.1
      DEPENDS ${prog} ${CMAKE_CURRENT_SOURCE_DIR}/manpage.py VERBATIM)
    list(APPEND man_pages ${man_dir}/${prog}.1.gz)
  endforeach()
  add_custom_target(recolab_man ALL DEPENDS ${man_pages})
  install(FILES ${man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()

# Bash completion written by recolab-cli itself from its commands' --help, where bash-completion looks.
if(TARGET recolab-cli)
  set(completion ${CMAKE_CURRENT_BINARY_DIR}/recolab-cli.bash-completion)
  add_custom_command(OUTPUT ${completion}
    COMMAND $<TARGET_FILE:recolab-cli> completion bash > ${completion}
    DEPENDS recolab-cli VERBATIM)
  add_custom_target(recolab_completion ALL DEPENDS ${completion})
  install(FILES ${completion} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
          RENAME recolab-cli)
endif()

set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "recolab")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Workbench for co-evolving modular robot bodies and brains")
set(CPACK_PACKAGE_DESCRIPTION "ReCoLab co-evolves the body and neural controller of RoboGen-style modular robots in a
 deterministic Bullet simulation, with optional lifetime reinforcement learning (ReCoAl). It includes a Qt workbench
 (arena editor, live plots, genealogy, 3D replay) and a command line, and exports STL parts and Arduino code.")
set(CPACK_PACKAGE_CONTACT "ReCoLab developers <recolab-dev@lists.recolab.org>")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "ReCoLab developers <recolab-dev@lists.recolab.org>")
set(CPACK_PACKAGE_VENDOR "ReCoLab developers")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE amd64)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Runtime tools the package uses but does not link: Mesa for the 3D view, ffmpeg for video export of replays;
# admesh for mesh checks is optional; openscad makes the parametric bars' printed halves from RoboGen's
# templates (without it, `export --stl` writes ReCoLab's generated bar and warns).
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS
    "libgl1-mesa-dri, ffmpeg, admesh, openscad, arduino-mk, openmpi-bin, python3, python3-matplotlib, python3-scipy")
set(CPACK_STRIP_FILES ON)
include(CPack)
