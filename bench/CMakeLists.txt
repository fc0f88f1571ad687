# Every bench/cli/NAME.c is a small executable build/bench/NAME around a function of the
# hexi_bench library (bench/*.c), which `hexi bench NAME` also calls.
file(GLOB bench_cli_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli/*.c")
foreach(src ${bench_cli_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(bench_${name} ${src})
  target_link_libraries(bench_${name} PRIVATE ${HEXI_LIBS})
  set_target_properties(bench_${name} PROPERTIES OUTPUT_NAME ${name} RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
endforeach()
