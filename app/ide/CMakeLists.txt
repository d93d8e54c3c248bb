# acumen: the Qt6 IDE. Reusable widgets live in acumen_ide_lib so the GUI tests link them;
# main.cpp only parses the command line and shows the MainWindow.
set(CMAKE_AUTOMOC ON)
set(CMAKE_AUTORCC ON)

file(GLOB ACUMEN_IDE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
list(REMOVE_ITEM ACUMEN_IDE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)

add_library(acumen_ide_lib STATIC ${ACUMEN_IDE_SOURCES} ${PROJECT_SOURCE_DIR}/resources/acumen.qrc)
acumen_set_warnings(acumen_ide_lib)
target_include_directories(acumen_ide_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(acumen_ide_lib PUBLIC ACUMEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# An installed IDE finds its examples relative to its own folder (bin/ -> share/acumen/), so
# any prefix works (packaging/CMakeLists.txt).
include(GNUInstallDirs)
file(RELATIVE_PATH ACUMEN_DATA_REL "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}"
     "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/acumen")
target_compile_definitions(acumen_ide_lib PRIVATE ACUMEN_DATA_REL="${ACUMEN_DATA_REL}")
# The scene graph only, never acumen::render: that links OSMesa, whose GL entry points would
# shadow the system's libGL that the QOpenGLWidget draws with (render/CMakeLists.txt). The
# software 3D path runs OSMesa in the helper acumen-cli-render (scene_surface.h), found beside
# the IDE, at the installed libexec path, or in this build tree.
# The examples browser renders thumbnails with `acumen-cli render` (examples_browser.h): beside
# the installed IDE, else the build tree's.
target_compile_definitions(acumen_ide_lib PRIVATE ACUMEN_BUILD_CLI="$<TARGET_FILE:acumen-cli>")
add_dependencies(acumen_ide_lib acumen-cli)
target_link_libraries(acumen_ide_lib PUBLIC Qt6::Widgets Qt6::Charts Qt6::OpenGLWidgets Qt6::OpenGL
                      Qt6::Concurrent Qt6::Svg acumen_plot acumen::scene_graph acumen::core)
file(RELATIVE_PATH ACUMEN_IDE_RENDER_HELPER_REL "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}"
     "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBEXECDIR}/acumen")
target_compile_definitions(acumen_ide_lib PRIVATE
  ACUMEN_RENDER_HELPER_REL="${ACUMEN_IDE_RENDER_HELPER_REL}"
  ACUMEN_BUILD_RENDER_HELPER="$<TARGET_FILE:acumen-cli-render>")
add_dependencies(acumen_ide_lib acumen-cli-render)

add_executable(acumen main.cpp)
acumen_set_warnings(acumen)
target_link_libraries(acumen PRIVATE acumen_ide_lib)
