# acumen_render: Scene -> OpenSceneGraph, offscreen OSMesa snapshots. No Qt.
file(GLOB ACUMEN_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT ACUMEN_RENDER_SOURCES)
  set(ACUMEN_RENDER_SOURCES ${PROJECT_SOURCE_DIR}/core/support/empty.cpp)
endif()
add_library(acumen_render STATIC ${ACUMEN_RENDER_SOURCES})
add_library(acumen::render ALIAS acumen_render)
acumen_set_warnings(acumen_render)
target_include_directories(acumen_render PUBLIC ${PROJECT_SOURCE_DIR}
                           SYSTEM PUBLIC ${OPENSCENEGRAPH_INCLUDE_DIRS})
# OSMesa first: OSG's GL entry points must resolve to OSMesa for offscreen rendering.
target_link_libraries(acumen_render PUBLIC acumen::core PkgConfig::OSMESA ${OPENSCENEGRAPH_LIBRARIES}
                      OpenGL::GL)
