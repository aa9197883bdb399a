# phong_cpu: the exact CPU renderer (double precision, analytic builtins). Depends on phong_core.
file(GLOB PHONG_CPU_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(phong_cpu STATIC ${PHONG_CPU_SOURCES})
target_link_libraries(phong_cpu PUBLIC phong_core Threads::Threads)
set_target_properties(phong_cpu PROPERTIES POSITION_INDEPENDENT_CODE ON)
