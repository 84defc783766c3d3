# sp_fuzz_target(<name> DEPS <libs>): fuzz/<name>_fuzz.cc defines
# LLVMFuzzerTestOneInput. With SPATIALPIN_FUZZ it becomes <name>_fuzz, a
# libFuzzer binary (run by scripts/run_fuzz.sh, `make fuzz`); in a test build
# it becomes <name>_replay, which the ctest fuzz_replay_<name> runs on
# fuzz/corpus/<name>/ so that CI replays every committed input (under ASan +
# UBSan, as the whole suite runs in `make test`).
set(SP_FUZZ_TARGETS "" CACHE INTERNAL "")
function(sp_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzz.cc)
  if(SPATIALPIN_FUZZ)
    add_executable(${name}_fuzz ${source})
    target_include_directories(${name}_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name}_fuzz PRIVATE ${ARG_DEPS})
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
    set(SP_FUZZ_TARGETS ${SP_FUZZ_TARGETS} ${name} CACHE INTERNAL "")
  endif()
  if(SPATIALPIN_BUILD_TESTS)
    add_executable(${name}_replay ${source} ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cc)
    target_include_directories(${name}_replay PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name}_replay PRIVATE ${ARG_DEPS})
    add_test(NAME fuzz_replay_${name} COMMAND ${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_replay_${name} PROPERTIES TIMEOUT 300 LABELS fuzz_replay ENVIRONMENT "${SP_LSAN_OPTIONS}")
  endif()
endfunction()

sp_fuzz_target(motion_plan DEPS sp_plan)
sp_fuzz_target(question DEPS sp_reason)
sp_fuzz_target(vlm_reply DEPS sp_reason sp_models)
sp_fuzz_target(model_card DEPS sp_models)
sp_fuzz_target(frame_json DEPS sp_scene)
sp_fuzz_target(mesh DEPS sp_mesh)
sp_fuzz_target(ply DEPS sp_mesh)
sp_fuzz_target(server_body DEPS sp_serve)
