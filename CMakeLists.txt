cmake_minimum_required(VERSION 3.25)
project(spatialpin VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(SPATIALPIN_BUILD_TESTS "Build the GoogleTest suite" ON)

include(cmake/Dependencies.cmake)

# Sources are found by folder so that each domain folder owns its files; tests
# sit beside the code as *_test.cc and are built into one binary per folder.
set(SP_SRC_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/src)
set(SP_DOMAINS util geometry image mesh render models scene reason plan eval)

set(SP_LIB_SOURCES)
foreach(domain IN LISTS SP_DOMAINS)
  file(GLOB_RECURSE domain_sources CONFIGURE_DEPENDS
       ${SP_SRC_ROOT}/spatialpin/${domain}/*.cc)
  list(FILTER domain_sources EXCLUDE REGEX "_test\\.cc$|_bench\\.cc$")
  list(APPEND SP_LIB_SOURCES ${domain_sources})
endforeach()

add_library(spatialpin STATIC ${SP_LIB_SOURCES})
target_include_directories(spatialpin PUBLIC ${SP_SRC_ROOT})
target_compile_definitions(spatialpin PUBLIC SPATIALPIN_VERSION="${PROJECT_VERSION}")
target_compile_options(spatialpin PRIVATE -Wall -Wextra -Wno-unused-parameter)
target_link_libraries(spatialpin PUBLIC sp_deps)

# CGAL's optimal OBB is ~200x slower unoptimised and heavy to compile: keep it
# in one translation unit and always build it with -O2.
set_source_files_properties(${SP_SRC_ROOT}/spatialpin/geometry/obb_cgal.cc
  PROPERTIES COMPILE_OPTIONS "-O2;-DNDEBUG")

file(GLOB SP_CLI_SOURCES CONFIGURE_DEPENDS ${SP_SRC_ROOT}/spatialpin/cli/*.cc)
list(FILTER SP_CLI_SOURCES EXCLUDE REGEX "_test\\.cc$")
add_executable(spatialpin_cli ${SP_CLI_SOURCES})
set_target_properties(spatialpin_cli PROPERTIES OUTPUT_NAME spatialpin)
target_link_libraries(spatialpin_cli PRIVATE spatialpin CLI11::CLI11)

if(SPATIALPIN_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
  foreach(domain IN LISTS SP_DOMAINS ITEMS cli)
    file(GLOB_RECURSE domain_tests CONFIGURE_DEPENDS
         ${SP_SRC_ROOT}/spatialpin/${domain}/*_test.cc)
    if(domain_tests)
      add_executable(${domain}_test ${domain_tests})
      target_link_libraries(${domain}_test PRIVATE spatialpin GTest::gtest_main GTest::gmock)
      target_compile_definitions(${domain}_test PRIVATE
        SPATIALPIN_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
        SPATIALPIN_CLI="$<TARGET_FILE:spatialpin_cli>")
      if(domain STREQUAL "cli")
        add_dependencies(cli_test spatialpin_cli)
      endif()
      gtest_discover_tests(${domain}_test
        WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
        DISCOVERY_TIMEOUT 60
        PROPERTIES TIMEOUT 600)
    endif()
  endforeach()
endif()
