file(GLOB PHONG_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(phong_core STATIC ${PHONG_CORE_SOURCES})
target_include_directories(phong_core PUBLIC ${PROJECT_SOURCE_DIR})
# GLM and the standard library only: linking Qt or GL here would be a bug.
target_link_libraries(phong_core PUBLIC glm::glm)
set_target_properties(phong_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
