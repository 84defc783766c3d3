# The `spatialpin` Python module (pybind11) over the library, and its pytest
# suite in CTest. Debian's interpreter is the one with python3-numpy and
# python3-pytest; a pyenv `python3` earlier on PATH has neither, so the
# interpreter is named, not searched for.
set(SPATIALPIN_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python interpreter the module is built for")
set(Python_EXECUTABLE ${SPATIALPIN_PYTHON})
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)

file(GLOB SP_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
pybind11_add_module(spatialpin_python MODULE ${SP_PY_SOURCES})
# Only the folders the module uses; their archives go into a shared object,
# so they are built position-independent.
set(SP_PY_DOMAINS util geometry image mesh render models scene synth reason plan pipeline eval)
foreach(domain IN LISTS SP_PY_DOMAINS)
  get_target_property(type sp_${domain} TYPE)
  if(type STREQUAL "STATIC_LIBRARY")
    set_target_properties(sp_${domain} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
endforeach()
target_link_libraries(spatialpin_python PRIVATE sp_pipeline sp_eval)
target_compile_options(spatialpin_python PRIVATE -Wall -Wextra -Wno-unused-parameter)

# The package in the build tree, importable with PYTHONPATH=<build>/python:
# the extension beside the package's pure-Python files and stubs.
set(SP_PY_PACKAGE ${CMAKE_BINARY_DIR}/python/spatialpin)
set_target_properties(spatialpin_python PROPERTIES OUTPUT_NAME _native LIBRARY_OUTPUT_DIRECTORY ${SP_PY_PACKAGE})
file(GLOB SP_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/spatialpin/*)
foreach(file IN LISTS SP_PY_FILES)
  get_filename_component(name ${file} NAME)
  add_custom_command(TARGET spatialpin_python POST_BUILD
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${file} ${SP_PY_PACKAGE}/${name})
endforeach()

# Under the sanitizers the extension needs ASan's runtime loaded before
# anything else in the interpreter, and libstdc++ with it (ASan's throw
# interceptor needs it present at start-up; CPython does not link it);
# CPython's own allocations are left out of leak checking.
set(SP_PY_SANITIZER_ENV)
if(SPATIALPIN_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE SP_LIBASAN OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                  OUTPUT_VARIABLE SP_LIBSTDCXX OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(SP_PY_SANITIZER_ENV "LD_PRELOAD=${SP_LIBASAN} ${SP_LIBSTDCXX};ASAN_OPTIONS=detect_leaks=0")
endif()

if(SPATIALPIN_BUILD_TESTS)
  add_test(NAME python_tests
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;SPATIALPIN_CLI=$<TARGET_FILE:spatialpin_cli>;PYTHONDONTWRITEBYTECODE=1;${SP_PY_SANITIZER_ENV}"
    TIMEOUT 900)
endif()
