# phong_io: scene JSON (nlohmann-json), image files (stb_image_write), presets, MTL, and the one
# Assimp adapter. Depends on phong_core; no Qt, no GL.
file(GLOB PHONG_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(phong_io STATIC ${PHONG_IO_SOURCES})
target_link_libraries(phong_io PUBLIC phong_core PRIVATE nlohmann_json::nlohmann_json assimp::assimp)
target_include_directories(phong_io PRIVATE /usr/include/stb)
target_compile_definitions(phong_io PRIVATE PHONG_DATA_DIR="${PROJECT_SOURCE_DIR}/core/data")
set_target_properties(phong_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
