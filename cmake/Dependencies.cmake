# Every dependency comes from a Debian 12 package. A missing one stops
# configure with the name of the package that provides it.

macro(stripeslam_require name apt_package)
  find_package(${name} ${ARGN} QUIET)
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR
      "stripeslam needs ${name}: install it with\n"
      "  sudo apt-get install ${apt_package}\n"
      "(or run scripts/install-deps, which installs everything).")
  endif()
endmacro()

stripeslam_require(Eigen3 libeigen3-dev NO_MODULE)
stripeslam_require(Ceres libceres-dev)
stripeslam_require(OpenCV libopencv-dev COMPONENTS core imgproc imgcodecs calib3d)
stripeslam_require(yaml-cpp libyaml-cpp-dev)
stripeslam_require(CLI11 libcli11-dev)
stripeslam_require(nlohmann_json nlohmann-json3-dev)
stripeslam_require(ZLIB zlib1g-dev)
stripeslam_require(BZip2 libbz2-dev)

# SuiteSparse has no CMake config on Debian 12; Ceres links it, and we check
# that the headers are there so the sparse Cholesky path is the real one.
find_path(SUITESPARSE_CHOLMOD_INCLUDE cholmod.h PATH_SUFFIXES suitesparse)
if(NOT SUITESPARSE_CHOLMOD_INCLUDE)
  message(FATAL_ERROR
    "stripeslam needs SuiteSparse (CHOLMOD): install it with\n"
    "  sudo apt-get install libsuitesparse-dev")
endif()

if(STRIPESLAM_BUILD_TESTS)
  stripeslam_require(GTest libgtest-dev)
endif()
if(STRIPESLAM_BUILD_BENCHMARKS)
  stripeslam_require(benchmark libbenchmark-dev)
endif()
