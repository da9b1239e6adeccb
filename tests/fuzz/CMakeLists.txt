# libFuzzer harnesses for the model-file + URDF loader and the experiment-
# config reader (issue 9). Nothing here is built unless DIRCON_BUILD_FUZZERS
# is ON, which needs clang; scripts/fuzz.sh configures such a build and runs
# both harnesses on a scratch copy of corpus/<harness>/.
if(NOT DIRCON_BUILD_FUZZERS)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "DIRCON_BUILD_FUZZERS needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
                      "configure with -DCMAKE_CXX_COMPILER=clang++ (see scripts/fuzz.sh)")
endif()

# The code under test is instrumented for coverage and ASan + UBSan (a UBSan
# report aborts, so libFuzzer records it as a crash). The transcription and
# reference libraries are linked only for convergence_order's registration
# (its schema) and are left uninstrumented: no fuzz input reaches them.
set(DIRCON_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
foreach(lib dircon_multibody dircon_experiment)
  target_compile_options(${lib} PRIVATE ${DIRCON_FUZZ_SANITIZERS} -fsanitize=fuzzer-no-link)
endforeach()

function(dircon_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE ${DIRCON_FUZZ_SANITIZERS} -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE ${DIRCON_FUZZ_SANITIZERS} -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE DIRCON_SOURCE_DIR="${DIRCON_SOURCE_DIR}")
endfunction()

dircon_add_fuzzer(fuzz_model_loader fuzz_model_loader.cpp)
target_link_libraries(fuzz_model_loader PRIVATE dircon_multibody)

# convergence_order.cpp is compiled in (as in the dircon executable) so its
# static registration puts its schema into Registry::global().
dircon_add_fuzzer(fuzz_experiment_config fuzz_experiment_config.cpp ${DIRCON_SOURCE_DIR}/src/experiment/convergence_order.cpp)
target_link_libraries(fuzz_experiment_config PRIVATE dircon_experiment dircon_transcription dircon_reference)
