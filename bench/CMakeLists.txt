# Benchmarks: separate executables that print ratios against hand-written C++ loops.
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/ide_responsiveness_bench.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/scene_view_fps_bench.cpp)
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  acumen_set_warnings(${name})
  target_link_libraries(${name} PRIVATE acumen::render acumen::core)
  target_compile_definitions(${name} PRIVATE ACUMEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
# sweep_bench starts acumen-cli processes against the in-process sweep.
if(TARGET acumen-cli)
  add_dependencies(sweep_bench acumen-cli)
  target_compile_definitions(sweep_bench PRIVATE ACUMEN_CLI="$<TARGET_FILE:acumen-cli>")
endif()
# The IDE's Stop latency and large-file timings (needs a display: xvfb-run).
if(TARGET acumen_ide_lib)
  add_executable(ide_responsiveness_bench ide_responsiveness_bench.cpp)
  acumen_set_warnings(ide_responsiveness_bench)
  target_link_libraries(ide_responsiveness_bench PRIVATE acumen_ide_lib)
  target_compile_definitions(ide_responsiveness_bench PRIVATE
    ACUMEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The 3D view's frame rate, OpenGL surface against the software image path (xvfb-run).
  add_executable(scene_view_fps_bench scene_view_fps_bench.cpp)
  acumen_set_warnings(scene_view_fps_bench)
  target_link_libraries(scene_view_fps_bench PRIVATE acumen_ide_lib)
  target_compile_definitions(scene_view_fps_bench PRIVATE ACUMEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
