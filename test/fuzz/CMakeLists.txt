# Fuzzing. Two forms of the same target test/fuzz/fuzz_feature_task.cpp:
# - fuzz_feature_task_replay (any compiler, always built with the tests): replays the seed corpus and fixed
#   pseudo-random inputs; registered with ctest.
# - fuzz_feature_task (libFuzzer): only with clang and -DVISPNMPC_BUILD_FUZZERS=ON, in a separate build directory,
#   e.g. tools/fuzz.sh (./run fuzz): CC=clang CXX=clang++, everything instrumented with
#   -fsanitize=fuzzer-no-link,address,undefined; ctest "fuzz_feature_task_60s" runs it for 60 s.
option(VISPNMPC_BUILD_FUZZERS "Build the libFuzzer targets (clang only)" OFF)

# Sequence files (fuzz_sequence_files.cpp, one executable per file the recorded-sequence programs read): the input
# replaces camera.xml, sequence.json, states.csv or the PNG frame of a valid one-frame sequence. Replays of the
# corpora (test/fuzz/corpus-<file>/) run in ctest; the libFuzzer forms run in ./run fuzz.
if(TARGET visp_apriltag)
  set(VISPNMPC_SEQUENCE_FUZZ_FILES camera_xml sequence_json states_csv png_frame)
  set(_i 0)
  foreach(_f ${VISPNMPC_SEQUENCE_FUZZ_FILES})
    add_executable(fuzz_${_f}_replay fuzz_sequence_files.cpp fuzz_replay_main.cpp)
    target_link_libraries(fuzz_${_f}_replay PRIVATE visp_apriltag vispnmpc_app ${VISP_LIBRARIES})
    target_compile_definitions(fuzz_${_f}_replay PRIVATE FUZZ_SEQUENCE_FILE=${_i})
    target_compile_options(fuzz_${_f}_replay PRIVATE -Wall -Wextra)
    file(GLOB _corpus_${_f} ${CMAKE_CURRENT_SOURCE_DIR}/corpus-${_f}/*)
    add_test(NAME fuzz_${_f}_replay COMMAND fuzz_${_f}_replay ${_corpus_${_f}})
    set_tests_properties(fuzz_${_f}_replay PROPERTIES TIMEOUT 120)
    if(VISPNMPC_BUILD_FUZZERS)
      add_executable(fuzz_${_f} fuzz_sequence_files.cpp)
      target_link_libraries(fuzz_${_f} PRIVATE visp_apriltag ${VISP_LIBRARIES})
      target_compile_definitions(fuzz_${_f} PRIVATE FUZZ_SEQUENCE_FILE=${_i})
      target_compile_options(fuzz_${_f} PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
      target_link_options(fuzz_${_f} PRIVATE -fsanitize=fuzzer,address,undefined)
      set_target_properties(fuzz_${_f} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
    endif()
    math(EXPR _i "${_i} + 1")
  endforeach()
endif()

if(NOT (TARGET visp_nmpc AND TARGET visp_sphere))
  return()
endif()

set(_fuzz_libs visp_nmpc visp_sphere vispnmpc_app ${VISP_LIBRARIES}) # vispnmpc_app: the finding file, new

add_executable(fuzz_feature_task_replay fuzz_feature_task.cpp fuzz_replay_main.cpp)
target_link_libraries(fuzz_feature_task_replay PRIVATE ${_fuzz_libs})
target_compile_options(fuzz_feature_task_replay PRIVATE -Wall -Wextra)
file(GLOB _corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/*)
add_test(NAME fuzz_feature_task_replay COMMAND fuzz_feature_task_replay ${_corpus})
set_tests_properties(fuzz_feature_task_replay PROPERTIES TIMEOUT 300)

# Optional ctest in an ordinary (e.g. GCC) build: builds the clang fuzz build directory through run_fuzz.sh and
# fuzzes for 60 s. Off by default: the clang ASan build of the modules takes several minutes on the 2-core machine,
# which would exceed the 10-minute budget of ./run test; the run itself is 60 s.
option(VISPNMPC_FUZZ_CTEST "Register ctest fuzz_feature_task_60s (needs clang++; builds build-fuzz on first run)" OFF)
if(VISPNMPC_FUZZ_CTEST AND NOT VISPNMPC_BUILD_FUZZERS)
  find_program(VISPNMPC_CLANGXX NAMES clang++ clang++-14)
  if(VISPNMPC_CLANGXX)
    add_test(NAME fuzz_feature_task_60s
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh 60 ${CMAKE_BINARY_DIR}/fuzz-build 2)
    set_tests_properties(fuzz_feature_task_60s PROPERTIES TIMEOUT 1800 LABELS fuzz)
  else()
    message(STATUS "clang++ not found: ctest fuzz_feature_task_60s skipped")
  endif()
endif()

if(VISPNMPC_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "VISPNMPC_BUILD_FUZZERS needs clang (configure with -DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_executable(fuzz_feature_task fuzz_feature_task.cpp)
  target_link_libraries(fuzz_feature_task PRIVATE ${_fuzz_libs})
  target_compile_options(fuzz_feature_task PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
  target_link_options(fuzz_feature_task PRIVATE -fsanitize=fuzzer,address,undefined)
  set_target_properties(fuzz_feature_task PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  add_test(NAME fuzz_feature_task_60s
           COMMAND fuzz_feature_task -max_total_time=60 -rss_limit_mb=4096 -print_final_stats=1
                   ${CMAKE_CURRENT_BINARY_DIR}/corpus-work ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
  set_tests_properties(fuzz_feature_task_60s PROPERTIES TIMEOUT 180)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus-work)
endif()
