# phong_io: scene JSON (nlohmann-json), image files (our PNG encoder, stb), presets, MTL, and
# the one model-import adapter. Depends on phong_core; no Qt, no GL.
file(GLOB PHONG_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(phong_io STATIC ${PHONG_IO_SOURCES})
# zlib (Debian zlib1g-dev) compresses PNG data (imageio.cpp); TBB filters its rows in parallel.
find_package(ZLIB REQUIRED)
# OpenEXR (Debian libopenexr-dev): the .exr float output of phong-render (floatimage.cpp).
find_package(OpenEXR CONFIG REQUIRED)
target_link_libraries(phong_io PUBLIC phong_core PRIVATE nlohmann_json::nlohmann_json ZLIB::ZLIB TBB::tbb phong_module
                      OpenEXR::OpenEXR)

# Assimp (Debian libassimp-dev) is in the module phong_assimp (lib/libphong_assimp.so): every
# Assimp call (assimp/assimpmodule.cpp), loaded by modelimport.cpp the first time a model is
# read or a format asked about. Nothing else links libassimp, so a program that reads no model
# never maps it (nor draco, minizip, …).
add_library(phong_assimp MODULE ${CMAKE_CURRENT_SOURCE_DIR}/assimp/assimpmodule.cpp)
target_link_libraries(phong_assimp PRIVATE phong_core assimp::assimp)
set_target_properties(phong_assimp PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# Everything that links phong_io can load it: build it first.
add_dependencies(phong_io phong_assimp)
# stb (Debian libstb-dev) has no CMake package: find its header rather than naming a path.
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
target_include_directories(phong_io SYSTEM PRIVATE ${STB_INCLUDE_DIR})
set_target_properties(phong_io PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The built-in material library is compiled in: each CSV row becomes a C++ initializer in
# build/.../generated/core/io/classicmaterials.inc (re-generated when the CSV changes).
set(PHONG_MATERIALS_CSV ${PROJECT_SOURCE_DIR}/core/data/classic-materials.csv)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PHONG_MATERIALS_CSV})
file(STRINGS ${PHONG_MATERIALS_CSV} _phong_csv_lines)
list(POP_FRONT _phong_csv_lines _phong_csv_header)
string(STRIP "${_phong_csv_header}" _phong_csv_header)
if(NOT _phong_csv_header STREQUAL "name,ka_r,ka_g,ka_b,kd_r,kd_g,kd_b,ks_r,ks_g,ks_b,shininess_gl,source")
  message(FATAL_ERROR "classic-materials.csv: unexpected header '${_phong_csv_header}'")
endif()
set(PHONG_CLASSIC_MATERIAL_ROWS "")
foreach(_line IN LISTS _phong_csv_lines)
  string(STRIP "${_line}" _line)
  if(_line STREQUAL "")
    continue()
  endif()
  string(REPLACE "," ";" _fields "${_line}")
  list(LENGTH _fields _n)
  if(NOT _n EQUAL 12)
    message(FATAL_ERROR "classic-materials.csv: row '${_line}' has ${_n} fields, expected 12")
  endif()
  list(GET _fields 0 _name)
  list(GET _fields 11 _source)
  if(_name MATCHES "[\"\\\\]" OR _source MATCHES "[\"\\\\]")
    message(FATAL_ERROR "classic-materials.csv: quote or backslash in row '${_line}'")
  endif()
  list(SUBLIST _fields 1 10 _numbers)
  foreach(_v IN LISTS _numbers)
    if(NOT _v MATCHES "^[0-9]+(\\.[0-9]+)?([eE][-+]?[0-9]+)?$")
      message(FATAL_ERROR "classic-materials.csv: '${_v}' in row '${_line}' is not a number")
    endif()
  endforeach()
  list(JOIN _numbers ", " _numbers)
  string(APPEND PHONG_CLASSIC_MATERIAL_ROWS "    {\"${_name}\", {${_numbers}}, \"${_source}\"},\n")
endforeach()
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/classicmaterials.inc.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/core/io/classicmaterials.inc @ONLY)
target_include_directories(phong_io PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
