# Fuzz targets (docs/fuzzing.md). Always: one replay executable per target (target source +
# replay_main.c, normal compiler, linked only to the library it tests) and a ctest fuzz.<name>
# replaying corpus/<name>/. With -DMR_FUZZ=ON and clang: libFuzzer binaries fuzz_<name>, with
# the libraries under test instrumented (-fsanitize=fuzzer-no-link,address,undefined).
option(MR_FUZZ "Also build libFuzzer binaries of the fuzz targets (clang only)" OFF)

# name:library pairs
set(MR_FUZZ_TARGETS json:mr_scene molang:mr_molang pack:mr_scene texture:mr_scene scene:mr_scene profile:mr_scene
    material:mr_scene)  # material: src/scene/material.c (pack materials)

if(MR_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MR_FUZZ=ON needs clang (-DCMAKE_C_COMPILER=clang); libFuzzer is part of clang")
  endif()
  set(MR_FUZZ_SAN -fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer
                  -fno-sanitize-recover=undefined,float-cast-overflow)
  # Coverage instrumentation for the code under test; the sanitizer runtimes reach every
  # executable linking these libraries (tests and the CLI included), so the whole build links.
  foreach(lib mr_core mr_molang mr_scene)
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${MR_FUZZ_SAN})
    target_link_options(${lib} INTERFACE -fsanitize=address,undefined)
  endforeach()
endif()

foreach(pair ${MR_FUZZ_TARGETS})
  string(REPLACE ":" ";" pair ${pair})
  list(GET pair 0 name)
  list(GET pair 1 lib)
  add_executable(fuzz_replay_${name} fuzz_${name}.c replay_main.c)
  target_compile_options(fuzz_replay_${name} PRIVATE ${MR_WARN})
  target_compile_definitions(fuzz_replay_${name} PRIVATE MR_FUZZ_NAME="${name}")
  target_link_libraries(fuzz_replay_${name} PRIVATE ${lib})
  if(MR_SANITIZE AND name STREQUAL "texture")
    # the sanitizer build replays through an instrumented stb_image too, so an out-of-bounds write
    # inside stb (crash-jpeg-dht-counts-over-256.jpg: UBSan "index out of bounds") fails the test
    target_sources(fuzz_replay_${name} PRIVATE stb_image_impl.c)
    set_source_files_properties(stb_image_impl.c PROPERTIES COMPILE_OPTIONS "-w")
  endif()
  add_test(NAME fuzz.${name} COMMAND fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz.${name} PROPERTIES TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "replay ${name}: [0-9]+ inputs, [0-9]+ passed, 0 failed")
  if(MR_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.c)
    target_compile_options(fuzz_${name} PRIVATE ${MR_WARN} -fsanitize=fuzzer ${MR_FUZZ_SAN})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(fuzz_${name} PRIVATE ${lib})
    if(name STREQUAL "texture")  # an instrumented stb_image (third-party: its own warnings off)
      target_sources(fuzz_${name} PRIVATE stb_image_impl.c)
      set_source_files_properties(stb_image_impl.c PROPERTIES COMPILE_OPTIONS "-w")
    endif()
  endif()
endforeach()

# The profile corpus starts from the profile the program ships: fuzz.profile_seed fails when the
# seed and scenes/game-profile.json drift apart (refresh: cp scenes/game-profile.json
# fuzz/corpus/profile/shipped.json).
add_test(NAME fuzz.profile_seed COMMAND ${CMAKE_COMMAND} -E compare_files ${CMAKE_SOURCE_DIR}/scenes/game-profile.json
                                        ${CMAKE_CURRENT_SOURCE_DIR}/corpus/profile/shipped.json)

# fuzz.long: each target runs MR_FUZZ_LONG_SECONDS (default 30, env MR_FUZZ_SECONDS overrides)
# under libFuzzer in a clang build of its own (build*/fuzz-clang), when clang and its libFuzzer
# runtime are installed (skipped with a message otherwise). Registered by the normal build only:
# the sanitizer build would run the same fuzzers again.
set(MR_FUZZ_LONG_SECONDS 30 CACHE STRING "seconds per fuzz target in the ctest fuzz.long (0 = skip)")
if(NOT MR_FUZZ AND NOT MR_SANITIZE)
  add_test(NAME fuzz.long COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_bounded.sh ${CMAKE_SOURCE_DIR}
           ${CMAKE_BINARY_DIR} ${MR_FUZZ_LONG_SECONDS})
  set_tests_properties(fuzz.long PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 2400 LABELS "fuzz-long;no-asan")
endif()
