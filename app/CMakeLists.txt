# app/: the executables. phong-render links only core (no Qt, no GL): its `--backend gl` path
# dlopen()s the module phong_glbackend (built from ui/), so `--backend cpu` loads no GL library.
# phong_cli: the one command-line layer (common/commandline.h) of phong-render, phong-bench's
# commands and phong-gi-tradeoff, on CLI11 (Debian libcli11-dev, header-only). No Qt.
find_package(CLI11 2.1 REQUIRED)
add_library(phong_cli STATIC ${CMAKE_CURRENT_SOURCE_DIR}/common/commandline.cpp)
target_link_libraries(phong_cli PUBLIC phong_core phong_io PRIVATE CLI11::CLI11)

add_executable(phong-render ${CMAKE_CURRENT_SOURCE_DIR}/render/main.cpp)
target_link_libraries(phong-render PRIVATE phong_cli phong_core phong_io phong_cpu phong_module)
target_compile_definitions(phong-render PRIVATE PHONG_VERSION="${PROJECT_VERSION}")

if(PHONG_BUILD_UI)
  add_library(phong_glbackend MODULE ${CMAKE_CURRENT_SOURCE_DIR}/glbackend/glbackend.cpp)
  target_link_libraries(phong_glbackend PRIVATE phong_ui_gl)
  add_dependencies(phong-render phong_glbackend)

  add_executable(phong-editor ${CMAKE_CURRENT_SOURCE_DIR}/editor/main.cpp)
  target_link_libraries(phong-editor PRIVATE phong_ui)
  target_compile_definitions(phong-editor PRIVATE PHONG_VERSION="${PROJECT_VERSION}")
endif()

# phong-bench: the speed/accuracy benchmark (docs/performance.md). Qt GUI paints the plot
# (QPainter on a QImage); the GL configurations draw through phong_ui_gl's GlRenderer. Only
# `phong-bench interact` opens the editor's window (phong_ui, Qt Widgets) and drives it with
# Qt Test's window-system input.
if(PHONG_BUILD_UI)
  add_executable(phong-bench ${CMAKE_CURRENT_SOURCE_DIR}/bench/main.cpp
                             ${CMAKE_CURRENT_SOURCE_DIR}/bench/tradeoffplot.cpp
                             ${CMAKE_CURRENT_SOURCE_DIR}/bench/frame.cpp
                             ${CMAKE_CURRENT_SOURCE_DIR}/bench/glbench.cpp
                             ${CMAKE_CURRENT_SOURCE_DIR}/bench/numericsbench.cpp
                             ${CMAKE_CURRENT_SOURCE_DIR}/bench/interact.cpp)
  target_link_libraries(phong-bench PRIVATE phong_cli phong_core phong_io phong_cpu phong_analysis Qt6::Gui phong_ui_gl phong_ui
                                            Qt6::Test)
  target_compile_definitions(phong-bench PRIVATE PHONG_VERSION="${PROJECT_VERSION}")
endif()

# The floor that phong-render --backend cpu is measured against (docs/performance.md): the
# default scene by a naive two-thread double loop that writes a PPM. phong_core only.
add_executable(phong-naive-loop ${CMAKE_CURRENT_SOURCE_DIR}/bench/naiveloop.cpp)
target_link_libraries(phong-naive-loop PRIVATE phong_core)

# Float-vs-double measurement of the shading equation at its extremes (docs/numerics.md).
add_executable(phong-numerics ${CMAKE_CURRENT_SOURCE_DIR}/numerics/main.cpp)
target_link_libraries(phong-numerics PRIVATE phong_cli phong_core phong_analysis)

# The global-illumination trade-off measurements (docs/tradeoff.md, CONTRACT §5). Core only.
add_executable(phong-gi-tradeoff ${CMAKE_CURRENT_SOURCE_DIR}/gitradeoff/main.cpp)
target_link_libraries(phong-gi-tradeoff PRIVATE phong_cli phong_core phong_io phong_cpu)

# `cmake --install build --prefix DIR` gives DIR/bin/{phong-render,phong-editor,phong-bench,
# phong-numerics} and DIR/lib/lib{phong_glbackend,phong_assimp,phong_embree}.so. Every program
# finds the modules at <its own folder>/../lib (core/module/runtimemodule.h), so the tree runs
# from anywhere; the shaders are compiled into the binaries (Qt resources), and everything else
# of ours is linked statically. "lib" and not CMAKE_INSTALL_LIBDIR: the relative path is the
# executable's rule.
install(TARGETS phong-render phong-numerics RUNTIME DESTINATION bin)
install(TARGETS phong_assimp phong_embree LIBRARY DESTINATION lib)
if(PHONG_BUILD_UI)
  install(TARGETS phong-editor phong-bench RUNTIME DESTINATION bin)
  install(TARGETS phong_glbackend LIBRARY DESTINATION lib)
endif()
