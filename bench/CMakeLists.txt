# Benchmark executables (build/bench/NAME). The benchmarks themselves live in the
# hexi_bench library (bench/*.c); each executable here is a thin main.
add_executable(frames cli/frames.c)
target_link_libraries(frames PRIVATE ${HEXI_LIBS})
set_target_properties(frames PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
