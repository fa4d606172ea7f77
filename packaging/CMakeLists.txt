# Installation of shipped data and the Debian package (CPack).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/arenas ${PROJECT_SOURCE_DIR}/presets ${PROJECT_SOURCE_DIR}/examples
        DESTINATION ${RECOLAB_DATA_INSTALL_DIR} OPTIONAL)
