# Experiments that informed design choices; built (so they keep compiling) but not installed or packaged.
add_executable(multibody-probe multibody_probe.cpp)
target_link_libraries(multibody-probe PRIVATE recolab::core ${BULLET_LIBRARIES})
target_include_directories(multibody-probe PRIVATE ${PROJECT_SOURCE_DIR}/core/src ${PROJECT_SOURCE_DIR}/app/cli)
target_include_directories(multibody-probe SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
recolab_warnings(multibody-probe)

add_executable(learn-diagnose learn_diagnose.cpp)
target_link_libraries(learn-diagnose PRIVATE recolab::core)
recolab_warnings(learn-diagnose)
