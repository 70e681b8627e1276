# libFuzzer harnesses, one per reader (clang only; `make fuzz` configures build-fuzz with
# SRM_FUZZ=ON and runs fuzz/run.sh). The library itself is instrumented by the top-level
# CMakeLists.txt when SRM_FUZZ is on.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SRM_FUZZ needs clang (CC=clang)")
endif()
foreach(fmt obj off ply stl)
  string(TOUPPER ${fmt} FMT)
  add_executable(fuzz_${fmt} fuzz_reader.c)
  target_compile_definitions(fuzz_${fmt} PRIVATE SRM_FUZZ_FORMAT=SRM_FORMAT_${FMT})
  target_compile_options(fuzz_${fmt} PRIVATE -fsanitize=fuzzer,address,undefined
    -fno-sanitize-recover=all)
  target_link_options(fuzz_${fmt} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${fmt} PRIVATE srmesh_static)
endforeach()
