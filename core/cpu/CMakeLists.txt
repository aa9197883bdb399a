# phong_cpu: the exact CPU renderer (double precision, analytic builtins) and the path tracer of
# CONTRACT §5. Depends on phong_core.
# Triangle meshes (File geometry) are intersected with Embree 3 (Debian libembree-dev); Embree
# is private: nothing above core/cpu sees it.
find_package(embree 3 REQUIRED)
# The CPU renderer and the path tracer run their rows on TBB's workers (Debian libtbb-dev).
file(GLOB PHONG_CPU_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(phong_cpu STATIC ${PHONG_CPU_SOURCES})
target_link_libraries(phong_cpu PUBLIC phong_core PRIVATE embree TBB::tbb)
set_target_properties(phong_cpu PROPERTIES POSITION_INDEPENDENT_CODE ON)
