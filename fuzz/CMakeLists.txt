# fuzz/: libFuzzer harnesses for every reader of untrusted bytes (README.md here).
#  - Always: fuzz_replay_<target>, the harness with a small main that feeds it each file of
#    corpus/<target>/ once; ctest runs it (label core), so every input ever found stays fixed.
#  - With -DPHONG_FUZZ=ON (clang, `make fuzz`): fuzz_<target>, the libFuzzer binary
#    (-fsanitize=fuzzer,address,undefined; the project's code is built with coverage).
set(PHONG_FUZZ_TARGETS scene mtl material_preset light_preset model_precheck model_import texture)

foreach(t IN LISTS PHONG_FUZZ_TARGETS)
  add_executable(fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${t}.cpp
                                  ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp)
  target_link_libraries(fuzz_replay_${t} PRIVATE phong_core phong_io)
  add_test(NAME fuzz_replay.${t}
           COMMAND fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  set_tests_properties(fuzz_replay.${t} PROPERTIES LABELS core TIMEOUT 300)
  if(PHONG_FUZZ)
    add_executable(fuzz_${t} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${t}.cpp)
    target_link_libraries(fuzz_${t} PRIVATE phong_core phong_io)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    # The run-time modules (phong_assimp) are built with coverage too and refer to libFuzzer's
    # own symbols (__sancov_lowest_stack): the harness must export them, or dlopen fails.
    set_target_properties(fuzz_${t} PROPERTIES ENABLE_EXPORTS ON)
  endif()
endforeach()
# Under the sanitizers (make asan) the import replay ignores leaks inside libassimp (lsan.supp).
set_tests_properties(fuzz_replay.model_import PROPERTIES
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
# The import harness reaches Assimp through the phong_assimp module: build it with them.
add_dependencies(fuzz_replay_model_import phong_assimp)
if(PHONG_FUZZ)
  add_dependencies(fuzz_model_import phong_assimp)
endif()
