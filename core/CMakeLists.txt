# core/: the shading model and everything testable without Qt GUI or OpenGL.
#   phong_core  (model/) : value types, shading equation, tessellation. GLM + std only.
#   phong_io    (io/)    : scene JSON, image files, presets, model import (Assimp adapter).
#   phong_cpu   (cpu/)   : the exact CPU renderer (ground truth).
#   phong_analysis (analysis/): metrics, trade-off tables, precision sweeps, stability. phong_core only.
#   phong_view  (view/)  : camera gestures, scene bounds and clip planes, culling preparation. phong_core only.
#   phong_module (module/): loads the project's run-time modules (Assimp, Embree, the GL backend).
# Assimp and Embree sit in modules of their own (lib/libphong_assimp.so, lib/libphong_embree.so),
# loaded only when a scene has a model file.
add_subdirectory(module)
add_subdirectory(model)
add_subdirectory(io)
add_subdirectory(cpu)
add_subdirectory(analysis)
add_subdirectory(view)
