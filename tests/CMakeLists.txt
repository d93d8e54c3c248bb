# One test executable per test source (tests mirror sources one to one), so each stage
# builds and runs its tests on its own: tests/core/parser_test.cpp -> core_parser_test.
function(acumen_tests_in dir prefix)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
  foreach(src ${srcs})
    get_filename_component(stem ${src} NAME_WE)
    acumen_add_gtest(NAME ${prefix}_${stem} SOURCES ${src} LIBS ${ARGN} LABELS ${prefix})
  endforeach()
endfunction()

acumen_tests_in(core core acumen::core)
# The sanitizer build (debug preset) runs the core and CLI tests only, so it skips these.
option(ACUMEN_BUILD_RENDER_TESTS "Build the render/ tests" ON)
if(ACUMEN_BUILD_RENDER AND ACUMEN_BUILD_RENDER_TESTS)
  acumen_tests_in(render render acumen::render)
endif()
# The build split of issue 14: OSMesa first in acumen-cli-render, absent from the IDE.
if(ACUMEN_BUILD_RENDER AND ACUMEN_BUILD_IDE)
  add_test(NAME render_link_order
           COMMAND ${CMAKE_COMMAND} -DIDE=$<TARGET_FILE:acumen>
                   -DRENDERER=$<TARGET_FILE:acumen-cli-render>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/render/link_order.cmake)
  set_tests_properties(render_link_order PROPERTIES LABELS render)
endif()

# Command-line tests run the real acumen-cli binary.
file(GLOB CLI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*_test.cpp)
if(NOT ACUMEN_BUILD_RENDER)
  list(FILTER CLI_TEST_SOURCES EXCLUDE REGEX "/render_test\\.cpp$")
endif()
foreach(src ${CLI_TEST_SOURCES})
  get_filename_component(stem ${src} NAME_WE)
  acumen_add_gtest(NAME cli_${stem} SOURCES ${src} LIBS acumen::core LABELS cli)
  add_dependencies(cli_${stem} acumen-cli)
  target_compile_definitions(cli_${stem} PRIVATE ACUMEN_CLI="$<TARGET_FILE:acumen-cli>"
                             ACUMEN_HAS_RENDER=$<BOOL:${ACUMEN_BUILD_RENDER}>)
endforeach()

if(ACUMEN_BUILD_IDE AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/CMakeLists.txt)
  add_subdirectory(app)
endif()
