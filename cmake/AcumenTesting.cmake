# One helper registers every GoogleTest executable with CTest.
#   acumen_add_gtest(NAME name SOURCES a.cpp ... LIBS lib ... [LABELS l ...] [XVFB])
include(GoogleTest)
function(acumen_add_gtest)
  cmake_parse_arguments(T "XVFB" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  acumen_set_warnings(${T_NAME})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${T_NAME} PRIVATE
    ACUMEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ACUMEN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${T_NAME}
    DISCOVERY_MODE PRE_TEST
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
    PROPERTIES LABELS "${T_LABELS}" TIMEOUT 300)
endfunction()
