# acumen-cli: check, run, render, derive, semantics.
file(GLOB ACUMEN_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(acumen-cli ${ACUMEN_CLI_SOURCES})
acumen_set_warnings(acumen-cli)
target_link_libraries(acumen-cli PRIVATE acumen::render acumen::core)
