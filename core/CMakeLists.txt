# acumen_core: language, engine, solvers, traces, scenes. No Qt, no OSG.
# One static library per folder (stage group), so a stage builds and tests on its own;
# acumen::core links them all.
function(acumen_core_part name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT srcs)
    set(srcs ${CMAKE_CURRENT_SOURCE_DIR}/support/empty.cpp)
  endif()
  add_library(${name} STATIC ${srcs})
  acumen_set_warnings(${name})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PUBLIC ACUMEN_VERSION="${PROJECT_VERSION}")
  target_link_libraries(${name} PUBLIC ${ARGN})
endfunction()

acumen_core_part(acumen_support support Threads::Threads)
acumen_core_part(acumen_lang lang acumen_support)
# sym folds constants with the engine's built-ins (eval), so the two form a cycle of static
# libraries, which CMake links correctly.
acumen_core_part(acumen_sym sym acumen_lang acumen_eval)
acumen_core_part(acumen_eval eval acumen_lang acumen_sym Eigen3::Eigen)
if(TARGET asmjit::asmjit)
  target_link_libraries(acumen_eval PRIVATE asmjit::asmjit)
endif()
# The kernel loops run one operation over many lanes; -O3 vectorises them (element-wise IEEE
# operations, so the results are the same bits; -ffp-contract=off still forbids fused ones).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/eval/vm_kernel.cpp PROPERTIES
                            COMPILE_OPTIONS "-O3")
acumen_core_part(acumen_sim sim acumen_eval nlohmann_json::nlohmann_json acumen_sundials)
# oneTBB runs the runs of a parameter sweep in parallel (sim/sweep.cpp).
target_link_libraries(acumen_sim PRIVATE TBB::tbb)
acumen_core_part(acumen_scene scene acumen_sim acumen_eval)

add_library(acumen_core INTERFACE)
add_library(acumen::core ALIAS acumen_core)
target_link_libraries(acumen_core INTERFACE acumen_scene acumen_sim acumen_eval acumen_sym
                      acumen_lang acumen_support)
