# libFuzzer harnesses, one per reader (docs/reliability.md). Configured only with
# -DHEXI_FUZZ=ON and clang (make fuzz does both, in build-fuzz/).
set(HEXI_FUZZERS mesh frames_csv osim exo_urdf exo_any exo_yaml study motion external_loads
                 solver_json pressure_map)
add_custom_target(fuzzers)
foreach(f ${HEXI_FUZZERS})
  add_executable(fuzz_${f} fuzz_${f}.c)
  target_link_libraries(fuzz_${f} PRIVATE hexi_cad_in hexi_solver hexi_core)
  target_compile_definitions(fuzz_${f} PRIVATE HEXI_FUZZ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_options(fuzz_${f} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${f} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/fuzz")
  add_dependencies(fuzzers fuzz_${f})
endforeach()
