# phong_module: loads the project's own shared modules at run time (dlopen), from
# <folder of the executable>/../lib: the layout of build/ and of an install tree. phong_io loads
# the Assimp module through it, phong_cpu the Embree module, phong-render the GL backend.
# The standard library and the dynamic loader only.
add_library(phong_module STATIC ${CMAKE_CURRENT_SOURCE_DIR}/runtimemodule.cpp)
target_include_directories(phong_module PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(phong_module PRIVATE ${CMAKE_DL_LIBS})
set_target_properties(phong_module PROPERTIES POSITION_INDEPENDENT_CODE ON)
