# GUI tests of the IDE: QTest executables, one per *_test.cpp, run under Xvfb in CI
# (`xvfb-run -a ctest`). They write screenshots to build/tests/app/screenshots and keep
# settings and autosave files inside the build tree.
file(GLOB IDE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
set(IDE_TEST_HOME ${CMAKE_CURRENT_BINARY_DIR}/home)
foreach(src ${IDE_TEST_SOURCES})
  get_filename_component(stem ${src} NAME_WE)
  set(name app_${stem})
  add_executable(${name} ${src})
  set_target_properties(${name} PROPERTIES AUTOMOC ON)
  acumen_set_warnings(${name})
  target_link_libraries(${name} PRIVATE acumen_ide_lib Qt6::Test)
  target_compile_definitions(${name} PRIVATE
    ACUMEN_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    ACUMEN_SCREENSHOT_DIR="${CMAKE_CURRENT_BINARY_DIR}/screenshots"
    ACUMEN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${name} PROPERTIES LABELS "app" TIMEOUT 300 ENVIRONMENT
    "XDG_CONFIG_HOME=${IDE_TEST_HOME}/config;ACUMEN_AUTOSAVE_DIR=${IDE_TEST_HOME}/autosave;ACUMEN_NO_DIALOGS=1")
endforeach()

