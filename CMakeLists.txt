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
option(SPATIALPIN_BUILD_PYTHON "Build the Python module (python/; its archives then built position-independent)" ON)
# Sanitized builds instrument every target, so they are set before any is made.
option(SPATIALPIN_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SPATIALPIN_FUZZ "Build the libFuzzer targets in fuzz/ (clang; implies the sanitizers)" OFF)
# UBSan's null and alignment checks cost ~40 % of a sanitized compile and add
# little here: ASan reports a null dereference itself, and x86-64 does not
# fault on misaligned loads.
set(SP_SANITIZERS -fsanitize=address,undefined -fno-sanitize=null,alignment)
if(SPATIALPIN_SANITIZE OR SPATIALPIN_FUZZ)
  add_compile_options(${SP_SANITIZERS} -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Eigen picks its allocator by __SANITIZE_ADDRESS__; the translation units
  # built uninstrumented (below) must agree with the rest, or an Eigen
  # matrix made in one is freed wrongly in another.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=0)
  # What the tests check for the binaries they run (their own files are not
  # instrumented, so __SANITIZE_ADDRESS__ does not tell).
  add_compile_definitions(SPATIALPIN_SANITIZED=1)
endif()
# The libraries and the command compile as unity batches (~3x faster: the
# heavy headers are parsed and their templates instantiated once per batch
# rather than per file). Tests are not batched: each test file keeps its own
# helpers under short local names.
option(SPATIALPIN_UNITY_BUILD "Compile the libraries in unity batches" ON)
set(SP_UNITY_BATCH 16)
# The sanitized suite of `make test` (CMAKE_BUILD_TYPE=Sanitize): -O1 keeps
# ASan's slowdown small and compiles fast; -g1 (line tables only) gives
# reports with file:line at a fraction of -g's compile time.
set(CMAKE_CXX_FLAGS_SANITIZE "-O1 -g1 -DNDEBUG")
if(SPATIALPIN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SPATIALPIN_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage for the fuzzer in every library
endif()

include(cmake/Dependencies.cmake)

# One archive per domain folder, linked along the domain DAG below, so that a
# folder's tests build only what that folder stands on (TEST_DEPS: what its
# tests need beyond that, e.g. synth frames). `spatialpin` is all of them.
# Tests sit beside the code as *_test.cc, one test binary per folder.
set(SP_SRC_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/src)
set(SP_DOMAINS)
function(sp_domain name)
  cmake_parse_arguments(ARG "" "" "DEPS;TEST_DEPS" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${SP_SRC_ROOT}/spatialpin/${name}/*.cc)
  list(FILTER sources EXCLUDE REGEX "_test\\.cc$")
  set(target sp_${name})
  if(sources)
    add_library(${target} STATIC ${sources})
    set_target_properties(${target} PROPERTIES UNITY_BUILD ${SPATIALPIN_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE ${SP_UNITY_BATCH})
    target_include_directories(${target} PUBLIC ${SP_SRC_ROOT})
    target_compile_definitions(${target} PUBLIC SPATIALPIN_VERSION="${PROJECT_VERSION}")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-unused-parameter)
    target_link_libraries(${target} PUBLIC sp_deps)
    foreach(dep IN LISTS ARG_DEPS)
      target_link_libraries(${target} PUBLIC sp_${dep})
    endforeach()
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${SP_SRC_ROOT})
    target_link_libraries(${target} INTERFACE sp_deps)
    foreach(dep IN LISTS ARG_DEPS)
      target_link_libraries(${target} INTERFACE sp_${dep})
    endforeach()
  endif()
  set(SP_TEST_DEPS_${name} ${ARG_TEST_DEPS} PARENT_SCOPE)
  set(SP_DOMAINS ${SP_DOMAINS} ${name} PARENT_SCOPE)
endfunction()

# Foundations.
sp_domain(util)
sp_domain(geometry DEPS util)
sp_domain(image    DEPS util geometry)
sp_domain(mesh     DEPS util geometry TEST_DEPS render)
sp_domain(render   DEPS util geometry mesh)
# Model interfaces and every backend behind them.
sp_domain(models   DEPS util geometry image mesh)
# The scene: data model, frame and scene folders, stages 2-4.
sp_domain(scene    DEPS util geometry image mesh render models)
# Synthetic scenes with exact ground truth, for every layer's tests.
sp_domain(synth    DEPS util geometry image mesh render scene TEST_DEPS reason)
# Prompts, parsers, context, answerers, comparison.
sp_domain(reason   DEPS util geometry image mesh models scene TEST_DEPS synth)
sp_domain(plan     DEPS util geometry image mesh render models scene reason)
# One frame to a scene with the VLM, for every command, the server and batch.
sp_domain(pipeline DEPS util geometry image mesh models scene reason plan TEST_DEPS synth)
# Evaluation: benchmarks, metrics, importers of real datasets.
sp_domain(eval     DEPS util geometry image mesh models scene synth reason pipeline)
sp_domain(report   DEPS util image scene reason)
sp_domain(run      DEPS util image scene reason plan pipeline report)
sp_domain(serve    DEPS util mesh scene reason plan pipeline eval TEST_DEPS batch synth)
sp_domain(batch    DEPS util models scene synth reason pipeline eval)
sp_domain(bench    DEPS util geometry mesh render scene synth plan)

# The VLM prompts, one text file per stage, compiled into sp_reason.
include(cmake/EmbedResources.cmake)
file(GLOB SP_PROMPT_FILES CONFIGURE_DEPENDS ${SP_SRC_ROOT}/spatialpin/reason/prompts/*.txt)
sp_embed_resources(sp_reason FUNCTION EmbeddedPromptFiles HEADER spatialpin/reason/embedded_file.h
                   FILES ${SP_PROMPT_FILES})

add_library(spatialpin INTERFACE)
foreach(domain IN LISTS SP_DOMAINS)
  target_link_libraries(spatialpin INTERFACE sp_${domain})
endforeach()

# CGAL is ~200x slower unoptimised and heavy to compile: each use sits in one
# translation unit, always built with -O2 (so never in a unity batch), and not
# instrumented (CGAL's own code, several minutes to compile sanitized).
set(SP_CGAL_OPTIONS -O2 -DNDEBUG)
if(SPATIALPIN_SANITIZE OR SPATIALPIN_FUZZ)
  list(APPEND SP_CGAL_OPTIONS -fno-sanitize=all)
endif()
set_source_files_properties(
  ${SP_SRC_ROOT}/spatialpin/geometry/obb_cgal.cc
  ${SP_SRC_ROOT}/spatialpin/mesh/convex_hull_cgal.cc
  PROPERTIES COMPILE_OPTIONS "${SP_CGAL_OPTIONS}")
# cpp-httplib brings in <resolv.h>, whose `_res` macro breaks Eigen's headers
# later in a unity batch.
set_source_files_properties(
  ${SP_SRC_ROOT}/spatialpin/serve/deadline_http_server.cc
  ${SP_SRC_ROOT}/spatialpin/serve/spatial_server.cc
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# LibTorch's headers do not compile with clang 14 as C++20 (an incomplete
# c10::IValue in std::vector's constexpr members): with clang (the fuzz
# build) that one file is compiled as C++17.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set_source_files_properties(${SP_SRC_ROOT}/spatialpin/models/backends/torch_runner.cc
                              PROPERTIES COMPILE_OPTIONS "-std=c++17")
endif()

# LibTorch's headers cost ~20 s and 1.2 GB per translation unit: only
# models/backends/torch_runner.cc includes them (no header of ours does), and
# consumers of sp_models link LibTorch without seeing its include path.
target_link_libraries(sp_models PRIVATE ${TORCH_LIBRARIES})

file(GLOB SP_CLI_SOURCES CONFIGURE_DEPENDS ${SP_SRC_ROOT}/spatialpin/cli/*.cc)
list(FILTER SP_CLI_SOURCES EXCLUDE REGEX "_test\\.cc$")
add_executable(spatialpin_cli ${SP_CLI_SOURCES})
set_target_properties(spatialpin_cli PROPERTIES OUTPUT_NAME spatialpin UNITY_BUILD ${SPATIALPIN_UNITY_BUILD}
                                                UNITY_BUILD_BATCH_SIZE ${SP_UNITY_BATCH})
target_link_libraries(spatialpin_cli PRIVATE spatialpin CLI11::CLI11)

if(SPATIALPIN_BUILD_TESTS)
  enable_testing()
endif()
if(SPATIALPIN_BUILD_PYTHON AND SPATIALPIN_FUZZ)
  message(STATUS "spatialpin: the Python module is left out of fuzz builds")
elseif(SPATIALPIN_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# Sanitized, the leak checker skips the leaks of uninstrumented Debian
# libraries (cmake/lsan_suppressions.txt).
set(SP_LSAN_OPTIONS)
if(SPATIALPIN_SANITIZE)
  set(SP_LSAN_OPTIONS "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/cmake/lsan_suppressions.txt")
endif()

if(SPATIALPIN_BUILD_TESTS)
  include(cmake/SuiteTests.cmake)
  foreach(domain IN LISTS SP_DOMAINS ITEMS cli)
    file(GLOB_RECURSE domain_tests CONFIGURE_DEPENDS
         ${SP_SRC_ROOT}/spatialpin/${domain}/*_test.cc)
    if(domain_tests)
      add_executable(${domain}_test ${domain_tests})
      if(domain STREQUAL "cli")
        target_link_libraries(${domain}_test PRIVATE spatialpin)
      else()
        target_link_libraries(${domain}_test PRIVATE sp_${domain})
        foreach(dep IN LISTS SP_TEST_DEPS_${domain})
          target_link_libraries(${domain}_test PRIVATE sp_${dep})
        endforeach()
      endif()
      target_link_libraries(${domain}_test PRIVATE GTest::gtest_main GTest::gmock)
      # Sanitized, the test files themselves are not instrumented (what runs
      # under ASan + UBSan is the library and the command they drive): that
      # halves the sanitized build.
      if(SPATIALPIN_SANITIZE)
        target_compile_options(${domain}_test PRIVATE -fno-sanitize=all)
      endif()
      target_compile_definitions(${domain}_test PRIVATE
        SPATIALPIN_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
        SPATIALPIN_CLI="$<TARGET_FILE:spatialpin_cli>")
      if(domain STREQUAL "cli")
        add_dependencies(cli_test spatialpin_cli)
      endif()
      sp_add_suite_tests(${domain}_test TIMEOUT 1800 ENVIRONMENT "${SP_LSAN_OPTIONS}")
    endif()
  endforeach()
endif()

# One fuzz target per parser of untrusted text; in every test build their
# committed corpora are replayed as tests (fuzz/CMakeLists.txt).
if(SPATIALPIN_BUILD_TESTS OR SPATIALPIN_FUZZ)
  add_subdirectory(fuzz)
endif()
