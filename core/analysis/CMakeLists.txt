# phong_analysis: the analysis engines that measure the renderers — image metrics (RMSE, ΔE,
# error maps), the speed/accuracy trade-off tables, the float-vs-double precision sweeps and
# the numerical-stability classification. Depends on phong_core only: no Qt, no GL, no I/O.
file(GLOB PHONG_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(phong_analysis STATIC ${PHONG_ANALYSIS_SOURCES})
target_link_libraries(phong_analysis PUBLIC phong_core)
set_target_properties(phong_analysis PROPERTIES POSITION_INDEPENDENT_CODE ON)
