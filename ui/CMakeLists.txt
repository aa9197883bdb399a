# phong_ui: the Qt/OpenGL side. GlRenderer owns every GL object and draws the one image path
# (viewport, image export, `phong-editor --screenshot`, `phong-render --backend gl`).
# STATIC but position-independent because the MODULE phong_glbackend links it.
# Depends on core only (app -> ui -> core); no core target may link Qt or GL.
file(GLOB PHONG_UI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
add_library(phong_ui STATIC ${PHONG_UI_SOURCES})
set_target_properties(phong_ui PROPERTIES AUTOMOC ON POSITION_INDEPENDENT_CODE ON)
target_link_libraries(phong_ui PUBLIC Qt6::Widgets Qt6::OpenGL Qt6::OpenGLWidgets
                                      phong_core phong_io phong_cpu)
# QtCharts for the Accuracy panel's trade-off chart (Debian qt6-charts-dev).
find_package(Qt6 REQUIRED COMPONENTS Charts)
target_link_libraries(phong_ui PUBLIC Qt6::Charts)

# The GLSL is compiled in as Qt resources (":/shaders/phong.vert"), so the binaries need no
# shader files at run time. For a static library, Qt links the resource object into every
# consumer through the target's interface (no Q_INIT_RESOURCE needed).
qt_add_resources(phong_ui phong_shaders
    PREFIX /shaders
    BASE ${PROJECT_SOURCE_DIR}/shaders
    FILES ${PROJECT_SOURCE_DIR}/shaders/phong.vert
          ${PROJECT_SOURCE_DIR}/shaders/phong.frag
          ${PROJECT_SOURCE_DIR}/shaders/phongshading.glsl)
