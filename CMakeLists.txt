cmake_minimum_required(VERSION 3.25)
project(PhongEditor VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(PHONG_WERROR "Treat warnings as errors" OFF)
option(PHONG_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(PHONG_BUILD_UI "Build the Qt/OpenGL editor, GL backend and GL tests" ON)
option(PHONG_FUZZ "Build the libFuzzer targets of fuzz/ (clang only; make fuzz)" OFF)

# The project's warnings, as an interface target that every target built from this tree links
# privately (phong_apply_warnings at the end of this file walks the folders, so a new target
# gets them too); nothing else sees them, and headers of imported targets (Qt, GTest, Assimp…)
# come in as system headers. -Wshadow: a name that hides another (a local over a member, a
# parameter over a local, a lambda's over the enclosing one) is a bug waiting for an edit.
add_library(phong_warnings INTERFACE)
target_compile_options(phong_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
# GCC 12 reports false -Wrestrict positives inside libstdc++'s std::string at -O2/-O3
# (GCC bug 105329), which -Werror turns into failed builds of correct code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(phong_warnings INTERFACE -Wno-restrict)
endif()
if(PHONG_WERROR)
  target_compile_options(phong_warnings INTERFACE -Werror)
endif()
if(PHONG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(PHONG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PHONG_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage for libFuzzer in every library the harnesses link; the harness links the driver.
  # ASan only (UBSan runs in `make asan`): on these shared 2-core machines every exec counts.
  # PHONG_FUZZ_ASAN=OFF drops ASan too, for the long model_import run: Assimp is not
  # instrumented, and ASan's large-allocation path (a fresh mmap per Assimp line buffer) costs
  # that target more than half its time (fuzz/README.md).
  set(PHONG_FUZZ_ASAN ON CACHE BOOL "Build the libFuzzer targets with AddressSanitizer")
  if(PHONG_FUZZ_ASAN)
    add_compile_options(-fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address)
  else()
    add_compile_options(-fsanitize=fuzzer-no-link -fno-omit-frame-pointer)
  endif()
endif()

find_package(glm REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(assimp REQUIRED)
# TBB (Debian libtbb-dev): the one threading library of core/ (the CPU renderer, the path tracer,
# PNG filtering).
find_package(TBB REQUIRED)
find_package(GTest REQUIRED)

add_subdirectory(core)
if(PHONG_BUILD_UI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Test)
  add_subdirectory(ui)
endif()
add_subdirectory(app)

enable_testing()
add_subdirectory(tests)
add_subdirectory(fuzz)

# Every target that compiles sources of this tree (libraries, modules, executables, tests,
# fuzz harnesses, Qt's generated resource objects) links phong_warnings privately.
function(phong_apply_warnings dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(type MATCHES "^(EXECUTABLE|STATIC_LIBRARY|SHARED_LIBRARY|MODULE_LIBRARY|OBJECT_LIBRARY)$")
      target_link_libraries(${t} PRIVATE phong_warnings)
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    phong_apply_warnings(${sub})
  endforeach()
endfunction()
phong_apply_warnings(${PROJECT_SOURCE_DIR})
