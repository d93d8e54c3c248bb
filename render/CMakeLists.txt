# Two libraries, so that only what renders offscreen links OSMesa (issue 14):
#  * acumen_scene_graph: Scene -> OpenSceneGraph graph, shapes, images. Links OSG and the
#    system's GL, never OSMesa: the IDE draws this graph in a QOpenGLWidget with the desktop's
#    OpenGL (GPU, or llvmpipe under Xvfb).
#  * acumen_render (acumen::render): the offscreen renderer (an OSMesa context). OSMesa is
#    linked BEFORE the OSG libraries: OSMesa exports the whole GL API, and OSG calls GL 1.x
#    entry points directly, so whichever library comes first in the executable's DT_NEEDED
#    order receives them. For acumen-cli-render, the render tests and benches that must be
#    OSMesa; in the IDE it must be the system's libGL (GLVND dispatches to the current GLX
#    context; OSMesa's entry points do not), which is why the IDE links only the scene graph.
# No Qt in either.
set(ACUMEN_SCENE_GRAPH_SOURCES scene_graph.cpp shapes.cpp shape_batch.cpp image.cpp image_compare.cpp frame_request.cpp)
list(TRANSFORM ACUMEN_SCENE_GRAPH_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
add_library(acumen_scene_graph STATIC ${ACUMEN_SCENE_GRAPH_SOURCES})
add_library(acumen::scene_graph ALIAS acumen_scene_graph)
acumen_set_warnings(acumen_scene_graph)
target_include_directories(acumen_scene_graph PUBLIC ${PROJECT_SOURCE_DIR}
                           SYSTEM PUBLIC ${OPENSCENEGRAPH_INCLUDE_DIRS})
target_link_libraries(acumen_scene_graph PUBLIC acumen::core ${OPENSCENEGRAPH_LIBRARIES} OpenGL::GL)

add_library(acumen_render STATIC ${CMAKE_CURRENT_SOURCE_DIR}/offscreen.cpp)
add_library(acumen::render ALIAS acumen_render)
acumen_set_warnings(acumen_render)
# OSMesa first (see above): CMake emits a target's own libraries before those of its
# dependencies, so libOSMesa precedes libosg* and libGL on every link line that uses this.
target_link_libraries(acumen_render PUBLIC PkgConfig::OSMESA acumen::scene_graph)
