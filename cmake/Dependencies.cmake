# Every dependency is a Debian 12 package installed by scripts/install_deps.sh.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(CURL REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(assimp REQUIRED)
find_package(ompl REQUIRED)
find_package(Boost REQUIRED COMPONENTS filesystem)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
if(SPATIALPIN_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
find_package(benchmark QUIET)
# LibTorch (Debian's libtorch-dev ships TorchConfig.cmake); its headers are
# used by one translation unit only (models/backends/torch_runner.cc).
find_package(Torch REQUIRED)

# Debian ships OpenCV's module packages without a CMake config; find them.
find_path(OpenCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
set(SP_OPENCV_MODULES core imgproc imgcodecs videoio photo dnn)
set(OpenCV_LIBS)
foreach(module IN LISTS SP_OPENCV_MODULES)
  find_library(OpenCV_${module}_LIBRARY NAMES opencv_${module} REQUIRED)
  list(APPEND OpenCV_LIBS ${OpenCV_${module}_LIBRARY})
endforeach()

add_library(sp_deps INTERFACE)
target_include_directories(sp_deps SYSTEM INTERFACE ${OpenCV_INCLUDE_DIR} ${OMPL_INCLUDE_DIRS})
target_link_libraries(sp_deps INTERFACE
  ${OpenCV_LIBS} Eigen3::Eigen CGAL::CGAL CURL::libcurl OpenSSL::Crypto nlohmann_json::nlohmann_json
  spdlog::spdlog fmt::fmt TinyGLTF::TinyGLTF assimp::assimp ${OMPL_LIBRARIES}
  Boost::filesystem PkgConfig::HTTPLIB Threads::Threads)
