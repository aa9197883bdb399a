# phong_ui_editing: the Document (scene, the shared File mesh set, selection, undo), the
# scene's file (SceneFile: saving, recent files, recovery), model loading on a worker and the
# hookable message boxes. No GL: its tests run without an OpenGL context.
file(GLOB PHONG_UI_EDITING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
add_library(phong_ui_editing STATIC ${PHONG_UI_EDITING_SOURCES})
set_target_properties(phong_ui_editing PROPERTIES AUTOMOC ON POSITION_INDEPENDENT_CODE ON)
target_link_libraries(phong_ui_editing PUBLIC phong_ui_base Qt6::Widgets phong_core phong_io phong_view)
