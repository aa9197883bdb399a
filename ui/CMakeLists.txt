# ui/: the Qt side, one target per kind of code. Dependencies point one way:
#
#   phong_ui (the window: MainWindow and its controllers)
#     └─► phong_ui_panels (docks and dialogs) ─► phong_ui_widgets (viewport, small widgets)
#           ├─► phong_ui_editing (document, undo, model loading; no GL)
#           └─► phong_ui_gl (renderer, shaders, offscreen context; Qt Gui + OpenGL, no Widgets)
#   editing and gl both ─► phong_ui_base (header-only: ui::Outcome; Qt Core)
#   └─► core/ (phong_core, phong_io, phong_cpu)
#
# The GL backend module (phong-render --backend gl) and phong-bench link phong_ui_gl only, so
# they load neither Qt Widgets nor Qt Charts. All are STATIC but position-independent, because
# the MODULE phong_glbackend links phong_ui_gl. No core target may link Qt or GL.
add_subdirectory(base)
add_subdirectory(gl)
add_subdirectory(editing)
add_subdirectory(widgets)
add_subdirectory(panels)

file(GLOB PHONG_UI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
add_library(phong_ui STATIC ${PHONG_UI_SOURCES})
set_target_properties(phong_ui PROPERTIES AUTOMOC ON POSITION_INDEPENDENT_CODE ON)
target_link_libraries(phong_ui PUBLIC phong_ui_panels phong_ui_widgets phong_ui_editing phong_ui_gl
                                      Qt6::Widgets phong_core phong_io phong_cpu)

# The documents for Help → User Guide, rendered in the app (ui/helpmenu.h): ":/docs/README.md",
# ":/docs/docs/user-guide.md", … so the relative links between them resolve.
file(GLOB PHONG_DOC_PAGES RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
qt_add_resources(phong_ui phong_docs
    PREFIX /docs
    BASE ${PROJECT_SOURCE_DIR}
    FILES ${PROJECT_SOURCE_DIR}/README.md
          ${PROJECT_SOURCE_DIR}/docs/images/editor.png)
foreach(page IN LISTS PHONG_DOC_PAGES)
  list(APPEND PHONG_DOC_FILES ${PROJECT_SOURCE_DIR}/${page})
endforeach()
qt_add_resources(phong_ui phong_doc_pages
    PREFIX /docs
    BASE ${PROJECT_SOURCE_DIR}
    FILES ${PHONG_DOC_FILES})
