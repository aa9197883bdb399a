# phong_ui_gl: GlRenderer (the one drawing path: its resource cache, passes and frame), gizmo geometry, File
# meshes for the renderer and the process set-up of a Qt GUI application. Qt Gui + OpenGL
# only: the GL backend module and phong-bench link this and nothing else of ui/.
file(GLOB PHONG_UI_GL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
add_library(phong_ui_gl STATIC ${PHONG_UI_GL_SOURCES})
set_target_properties(phong_ui_gl PROPERTIES AUTOMOC ON POSITION_INDEPENDENT_CODE ON)
target_link_libraries(phong_ui_gl PUBLIC phong_ui_base Qt6::Gui Qt6::OpenGL phong_core phong_io phong_view)

# The GLSL is compiled in as Qt resources (":/shaders/phong.vert"), so the binaries need no
# shader files at run time. For a static library, Qt links the resource object into every
# consumer through the target's interface (no Q_INIT_RESOURCE needed).
qt_add_resources(phong_ui_gl phong_shaders
    PREFIX /shaders
    BASE ${PROJECT_SOURCE_DIR}/shaders
    FILES ${PROJECT_SOURCE_DIR}/shaders/phong.vert
          ${PROJECT_SOURCE_DIR}/shaders/phong.frag
          ${PROJECT_SOURCE_DIR}/shaders/phongshading.glsl
          ${PROJECT_SOURCE_DIR}/shaders/shadows.glsl
          ${PROJECT_SOURCE_DIR}/shaders/overlay.vert
          ${PROJECT_SOURCE_DIR}/shaders/overlay.frag
          ${PROJECT_SOURCE_DIR}/shaders/overlaydepth.frag
          ${PROJECT_SOURCE_DIR}/shaders/resolve.vert
          ${PROJECT_SOURCE_DIR}/shaders/resolve.frag
          ${PROJECT_SOURCE_DIR}/shaders/shadowmetric.vert
          ${PROJECT_SOURCE_DIR}/shaders/shadowmetric.frag)
