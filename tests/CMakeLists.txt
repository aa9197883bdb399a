# One executable per *_test.cpp. tests/core needs nothing (no display, no Qt GUI);
# tests/gl needs an OpenGL context (Xvfb) and carries the ctest label "gl": `ctest -LE gl`
# runs everywhere. Discovery runs at test time so GL tests are listed under Xvfb too.
include(GoogleTest)
find_package(rapidcheck QUIET)

set(PHONG_TEST_DEFS
    PHONG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PHONG_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    PHONG_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")

file(GLOB CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*_test.cpp)
foreach(src IN LISTS CORE_TESTS)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE phong_core phong_io phong_cpu phong_analysis phong_view GTest::gtest GTest::gtest_main)
  if(rapidcheck_FOUND)
    target_link_libraries(${name} PRIVATE rapidcheck)
    target_compile_definitions(${name} PRIVATE PHONG_HAVE_RAPIDCHECK=1)
  endif()
  target_compile_definitions(${name} PRIVATE ${PHONG_TEST_DEFS})
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)
endforeach()

if(PHONG_BUILD_UI)
  # tests/editing: the editing layer (Document, undo) with Qt but no window and no GL; Qt's
  # offscreen platform, so they need no display either.
  file(GLOB EDITING_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/editing/*_test.cpp)
  foreach(src IN LISTS EDITING_TESTS)
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE phong_ui_editing Qt6::Test GTest::gtest)
    target_compile_definitions(${name} PRIVATE ${PHONG_TEST_DEFS})
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS editing ENVIRONMENT QT_QPA_PLATFORM=offscreen)
  endforeach()

  # GL tests open real editor windows, which read and write QSettings, presets and recovery
  # files. They get a home of their own inside the build tree, emptied before each ctest run,
  # so neither the user's settings nor an earlier run can change what a test sees.
  set(PHONG_TEST_HOME ${CMAKE_CURRENT_BINARY_DIR}/test-home)
  add_test(NAME clean-test-home COMMAND ${CMAKE_COMMAND} -E rm -rf ${PHONG_TEST_HOME})
  set_tests_properties(clean-test-home PROPERTIES FIXTURES_SETUP test-home LABELS gl)
  # HOME moves QSettings (~/.config), AppDataLocation (~/.local/share) and caches at once.
  # Qt's default platform with a DISPLAY is xcb, the one that has GL here.
  set(PHONG_GL_TEST_ENV "HOME=${PHONG_TEST_HOME}")
  # Set-up every GL test shares (main with the Qt application, offscreen context, fixture).
  add_library(phong_gltest_support STATIC gl/support/gltestsupport.cpp)
  target_link_libraries(phong_gltest_support PUBLIC phong_ui Qt6::Test GTest::gtest)
  file(GLOB GL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gl/*_test.cpp)
  foreach(src IN LISTS GL_TESTS)
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE phong_gltest_support phong_ui Qt6::Test GTest::gtest)
    target_compile_definitions(${name} PRIVATE ${PHONG_TEST_DEFS})
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS gl ENVIRONMENT ${PHONG_GL_TEST_ENV}
                                    FIXTURES_REQUIRED test-home)
  endforeach()
  # interact_test runs `phong-bench interact`, which opens the editor's window.
  add_dependencies(interact_test phong-bench)
  # The window layout again on a laptop screen: layout_test on an Xvfb of its own at 1366x768
  # (xvfb-run -a picks a free display, so it runs inside the suite's own xvfb-run too).
  find_program(XVFB_RUN xvfb-run)
  if(XVFB_RUN)
    add_test(NAME layout-1366x768
             COMMAND ${XVFB_RUN} -a -s "-screen 0 1366x768x24 -noreset" $<TARGET_FILE:layout_test>)
    set_tests_properties(layout-1366x768 PROPERTIES LABELS gl FIXTURES_REQUIRED test-home
                         ENVIRONMENT "${PHONG_GL_TEST_ENV};PHONG_EXPECT_SCREEN=1366x768")
    # The live window read off the X server: on a display no other test's window can cover.
    add_test(NAME nativeviewport-live-window
             COMMAND ${XVFB_RUN} -a -s "-screen 0 1920x1080x24 -noreset" $<TARGET_FILE:nativeviewport_test>
                     --gtest_filter=NativeViewport.anExposeShowsTheLastFrameAgainInTheLiveWindowWithoutDrawingIt)
    set_tests_properties(nativeviewport-live-window PROPERTIES LABELS gl FIXTURES_REQUIRED test-home
                         ENVIRONMENT "${PHONG_GL_TEST_ENV};PHONG_OWN_DISPLAY=1")
  endif()
endif()

# tests/bench: laws of the benchmark scripts (python3; peerscenes_test needs `assimp`).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME PeerScenes.spotSunAndModelTranslateForCyclesAndPovRay
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bench/peerscenes_test.py)
  set_tests_properties(PeerScenes.spotSunAndModelTranslateForCyclesAndPovRay PROPERTIES LABELS bench)
  add_test(NAME BenchScripts.eachIsRunByAMakeBenchTargetAndHasAShortHeader
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bench/benchscripts_test.py)
  set_tests_properties(BenchScripts.eachIsRunByAMakeBenchTargetAndHasAShortHeader PROPERTIES LABELS bench)
endif()

if(PHONG_BUILD_UI)
  # The install rules: `cmake --install` into a temporary prefix, then both commands run from
  # another folder and find their GL module there. Needs a display (gl) for the GL backend.
  add_test(NAME InstallTree.commandsRunFromAnyFolderAndLoadTheInstalledGlModule
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_tree_test.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(InstallTree.commandsRunFromAnyFolderAndLoadTheInstalledGlModule PROPERTIES
                       LABELS gl ENVIRONMENT "${PHONG_GL_TEST_ENV}" FIXTURES_REQUIRED test-home)
endif()

# Command-line tests run the installed-layout binaries (build/bin) as a user would;
# commandline_test checks the layer they share (phong_cli, app/common/commandline.h) directly.
file(GLOB CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*_test.cpp)
foreach(src IN LISTS CLI_TESTS)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE phong_cli phong_core phong_io GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ${PHONG_TEST_DEFS})
  add_dependencies(${name} phong-render phong-gi-tradeoff phong-naive-loop)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)
endforeach()
# editor_cli_test runs phong-editor --screenshot beside phong-render (skipped without a display).
if(PHONG_BUILD_UI AND TARGET editor_cli_test)
  add_dependencies(editor_cli_test phong-editor)
endif()
