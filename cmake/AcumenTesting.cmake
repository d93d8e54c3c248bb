# One helper registers every GoogleTest executable with CTest.
#   acumen_add_gtest(NAME name SOURCES a.cpp ... LIBS lib ... [LABELS l ...] [XVFB])
include(GoogleTest)
# Every case its own CTest test (parallel, named in the report), or one test per executable:
# the sanitizer build (debug preset) turns this off, as each ASan process costs about a
# second to start and the suite has ~600 cases.
option(ACUMEN_GTEST_PER_CASE "Register each GoogleTest case as its own CTest test" ON)
function(acumen_add_gtest)
  cmake_parse_arguments(T "XVFB" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  acumen_set_warnings(${T_NAME})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${T_NAME} PRIVATE
    ACUMEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ACUMEN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(ACUMEN_GTEST_PER_CASE)
    gtest_discover_tests(${T_NAME}
      DISCOVERY_MODE PRE_TEST
      WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
      PROPERTIES LABELS "${T_LABELS}" TIMEOUT 300)
  else()
    add_test(NAME ${T_NAME} COMMAND ${T_NAME} WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
    set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}" TIMEOUT 900)
  endif()
endfunction()
