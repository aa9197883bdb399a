# phong_view: what a view of a scene needs before anything is drawn, with no Qt and no GL —
# camera gestures (orbit, pan, zoom, frame), scene bounds and clip planes, and the per-mesh
# preparation of back-face culling and the per-object draw plan of the scene pass. phong_core only.
file(GLOB PHONG_VIEW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(phong_view STATIC ${PHONG_VIEW_SOURCES})
target_link_libraries(phong_view PUBLIC phong_core)
set_target_properties(phong_view PROPERTIES POSITION_INDEPENDENT_CODE ON)
