# SPDX-License-Identifier: GPL-3.0-or-later
# recolab_widgets: Qt 6 widgets over the core (never Bullet directly). One view, one class.
file(GLOB RECOLAB_WIDGET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
add_library(recolab_widgets STATIC ${RECOLAB_WIDGET_SOURCES} ${PROJECT_SOURCE_DIR}/resources/resources.qrc)
set_target_properties(recolab_widgets PROPERTIES AUTOMOC ON AUTORCC ON)
target_include_directories(recolab_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(recolab_widgets SYSTEM PUBLIC ${OPENSCENEGRAPH_INCLUDE_DIRS})
target_link_libraries(recolab_widgets PUBLIC recolab::core Qt6::Widgets Qt6::OpenGLWidgets Qt6::OpenGL
                      Qt6::PrintSupport Qt6::Svg QCustomPlotQt6::QCustomPlotQt6 ${OPENSCENEGRAPH_LIBRARIES})
recolab_warnings(recolab_widgets)
recolab_pch(widgets recolab_widgets HEADERS ${RECOLAB_PCH_CORE} ${RECOLAB_PCH_QT})
