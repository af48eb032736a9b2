# libFuzzer targets (tests/fuzz/README.md), built only with -DINCHM_FUZZ=ON and clang: the whole
# tree is then compiled with -fsanitize=fuzzer-no-link,address,undefined (top CMakeLists.txt).
foreach(target fuzz_scene fuzz_snapshot)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE inchm_core)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_compile_definitions(fuzz_snapshot PRIVATE INCHM_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
