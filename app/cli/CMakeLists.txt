# acumen-cli: check, pretty, run, semantics, derive, and render.
# `render` is the only command that needs OpenSceneGraph and OSMesa (which pull in LLVM): it
# lives in its own executable, acumen-cli-render, which `acumen-cli render` execs. So check
# and run start without loading the render layer (issue 16 item 7: ~2 ms and ~5 MB instead of
# ~0.1 s and 67 MB).
include(GNUInstallDirs)
file(GLOB ACUMEN_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM ACUMEN_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/render.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/render_serve.cpp)

add_executable(acumen-cli ${ACUMEN_CLI_SOURCES})
acumen_set_warnings(acumen-cli)
target_link_libraries(acumen-cli PRIVATE acumen::core)
# Where the installed acumen-cli finds its renderer: a path relative to its own directory
# (bin/ -> libexec/acumen/), so a relocated prefix (DESTDIR, CPack) still works.
file(RELATIVE_PATH ACUMEN_RENDER_HELPER_REL
     "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}"
     "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBEXECDIR}/acumen")
target_compile_definitions(acumen-cli PRIVATE ACUMEN_RENDER_HELPER_REL="${ACUMEN_RENDER_HELPER_REL}")

if(ACUMEN_BUILD_RENDER)
  # render_serve.cpp: `acumen-cli-render serve`, the IDE's software 3D path (OSMesa frames over a pipe).
  add_executable(acumen-cli-render main.cpp render.cpp render_serve.cpp)
  acumen_set_warnings(acumen-cli-render)
  target_link_libraries(acumen-cli-render PRIVATE acumen::render acumen::core)
  # Building acumen-cli builds its renderer too, so `acumen-cli render` works in the build tree.
  add_dependencies(acumen-cli acumen-cli-render)
endif()
