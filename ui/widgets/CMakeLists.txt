# phong_ui_widgets: the Viewport (QOpenGLWidget over GlRenderer) and its probe, and the small
# reusable widgets the panels are made of.
file(GLOB PHONG_UI_WIDGETS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
add_library(phong_ui_widgets STATIC ${PHONG_UI_WIDGETS_SOURCES})
set_target_properties(phong_ui_widgets PROPERTIES AUTOMOC ON POSITION_INDEPENDENT_CODE ON)
target_link_libraries(phong_ui_widgets PUBLIC phong_ui_gl phong_ui_editing Qt6::Widgets Qt6::OpenGLWidgets
                                              phong_core phong_io phong_cpu phong_analysis)
