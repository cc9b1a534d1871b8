# libFuzzer harnesses, one per reader (issues 10 and 12). Built only with
# -DAUTOBAL_FUZZ=ON and clang (the top CMakeLists.txt then instruments the
# whole library with ASan, UBSan and libFuzzer's coverage). scripts/fuzz.sh
# builds them, seeds them and runs each for a set time; CTest has a short run
# of each under the label `fuzz` (this build directory only).
set(AUTOBAL_FUZZ_SECONDS 4 CACHE STRING "seconds of each harness in the CTest fuzz run")
foreach(name recording design catalogue drag_table drive_profile)
  add_executable(fuzz_${name} fuzz_${name}.c)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_${name} PRIVATE autobal_core)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_test(NAME fuzz_${name}
    COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh --run-only ${CMAKE_BINARY_DIR} ${AUTOBAL_FUZZ_SECONDS} ${name})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 120)
endforeach()
