# phong_ui_panels: the editor's docks (material, lights, objects, scene, presets, probe,
# accuracy) and dialogs (image export).
file(GLOB PHONG_UI_PANELS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
add_library(phong_ui_panels STATIC ${PHONG_UI_PANELS_SOURCES})
set_target_properties(phong_ui_panels PROPERTIES AUTOMOC ON POSITION_INDEPENDENT_CODE ON)
# QtCharts for the Accuracy panel's trade-off chart (Debian qt6-charts-dev).
find_package(Qt6 REQUIRED COMPONENTS Charts)
target_link_libraries(phong_ui_panels PUBLIC phong_ui_widgets phong_ui_editing phong_ui_gl
                                             Qt6::Widgets Qt6::Charts phong_core phong_io phong_cpu
                                             phong_analysis)
