# Every external dependency of the project, all from Debian 12 packages
# (scripts/install-deps.sh installs them). Nothing is downloaded at configure or build time.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
# asmjit: native code for the engine's kernels (core/eval/kernel_jit.h), on x86-64.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  find_package(asmjit REQUIRED CONFIG)
endif()

# oneTBB: the parallel runs of parameter sweeps (core/sim/sweep.h).
find_package(TBB REQUIRED)

# SUNDIALS (CVODE) for the stiff BDF semantics.
find_library(SUNDIALS_CVODE_LIB sundials_cvode REQUIRED)
find_library(SUNDIALS_NVECSERIAL_LIB sundials_nvecserial REQUIRED)
find_path(SUNDIALS_INCLUDE_DIR cvode/cvode.h REQUIRED)
add_library(acumen_sundials INTERFACE)
target_include_directories(acumen_sundials SYSTEM INTERFACE ${SUNDIALS_INCLUDE_DIR})
target_link_libraries(acumen_sundials INTERFACE ${SUNDIALS_CVODE_LIB} ${SUNDIALS_NVECSERIAL_LIB})

# OSMesa must be linked before the OpenSceneGraph libraries, so that OSG's GL calls resolve to
# OSMesa's software renderer when rendering offscreen.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(OpenSceneGraph 3.6 REQUIRED COMPONENTS osgDB osgViewer osgText osgGA osgUtil)
find_package(OpenGL REQUIRED)

if(ACUMEN_BUILD_IDE)
  find_package(Qt6 6.2 REQUIRED COMPONENTS Widgets Charts OpenGLWidgets OpenGL Test Concurrent Svg)
endif()

if(ACUMEN_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
