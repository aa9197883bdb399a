# phong_cpu: the exact CPU renderer (double precision, analytic builtins) and the path tracer of
# CONTRACT §5. Depends on phong_core. The CPU renderer and the path tracer run their rows on
# TBB's workers (Debian libtbb-dev).
file(GLOB PHONG_CPU_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(phong_cpu STATIC ${PHONG_CPU_SOURCES})
target_link_libraries(phong_cpu PUBLIC phong_core PRIVATE phong_module TBB::tbb)
set_target_properties(phong_cpu PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Triangle meshes (File geometry) are intersected with Embree 3 (Debian libembree-dev), in the
# module phong_embree (lib/libphong_embree.so) that core::TriangleRays loads at run time, the
# first time a render has a mesh: nothing else links libembree, so a scene of builtins never
# maps it (nor the TBB, draco … that Embree and Assimp bring).
find_package(embree 3 REQUIRED)
add_library(phong_embree MODULE ${CMAKE_CURRENT_SOURCE_DIR}/embree/embreemodule.cpp)
target_include_directories(phong_embree PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(phong_embree PRIVATE embree)
# Only the phongRays* entry points are exported.
set_target_properties(phong_embree PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# Everything that links phong_cpu can load it: build it first.
add_dependencies(phong_cpu phong_embree)
