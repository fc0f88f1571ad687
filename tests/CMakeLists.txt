# Every tests/test_*.c is one cmocka executable and one ctest test.
# Tests find bundled data through HEXI_DATA_DIR, shared data (../shared) through HEXI_SHARED_DIR, the executable through HEXI_EXE,
# and write scratch files under the build tree (HEXI_TEST_TMP).
file(GLOB test_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.c")
set(HEXI_TEST_TMP "${CMAKE_BINARY_DIR}/test-tmp")
file(MAKE_DIRECTORY "${HEXI_TEST_TMP}")
# Tests that audit allocations link alloc_count.c, which interposes malloc and friends (or
# uses ASan's allocation hooks): only these, since it replaces the allocator of the whole
# executable.
set(HEXI_ALLOC_COUNT_TESTS test_solver_alloc test_study_alloc)
set_source_files_properties("${CMAKE_CURRENT_SOURCE_DIR}/alloc_count.c" PROPERTIES COMPILE_OPTIONS -fno-builtin)
foreach(src ${test_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} "${CMAKE_CURRENT_SOURCE_DIR}/support.c")
  if(name IN_LIST HEXI_ALLOC_COUNT_TESTS)
    target_sources(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/alloc_count.c")
  endif()
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE ${HEXI_LIBS} PkgConfig::CMOCKA)
  target_compile_definitions(${name} PRIVATE
    HEXI_DATA_DIR="${HEXI_DATA_DIR}"
    HEXI_SHARED_DIR="${HEXI_SHARED_DIR}"
    HEXI_TEST_TMP="${HEXI_TEST_TMP}"
    HEXI_EXE="$<TARGET_FILE:hexi>")
  add_dependencies(${name} hexi)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES TIMEOUT 600)
endforeach()

# Tests with a C++ half (OpenCASCADE readers): tests/occt/*.cpp are linked into
# every test named in HEXI_OCCT_TESTS.
file(GLOB occt_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/occt/*.cpp")
if(occt_srcs)
  add_library(hexi_test_occt STATIC ${occt_srcs})
  target_include_directories(hexi_test_occt PRIVATE ${OpenCASCADE_INCLUDE_DIR})
  target_link_libraries(hexi_test_occt PUBLIC TKSTEP TKXSBase TKBRep TKernel TKMath TKXDESTEP TKXCAF TKLCAF TKCAF TKG3d TKTopAlgo)
endif()
# Tests that read hexi's exports back with OpenCASCADE.
set(HEXI_OCCT_TESTS test_export)
if(TARGET hexi_test_occt)
  target_link_libraries(hexi_test_occt PUBLIC TKIGES TKShHealing TKGeomBase)
  foreach(t ${HEXI_OCCT_TESTS})
    if(TARGET ${t})
      target_link_libraries(${t} PRIVATE hexi_test_occt)
      set_tests_properties(${t} PROPERTIES ENVIRONMENT
        "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/occt/lsan.supp:print_suppressions=0")
    endif()
  endforeach()
endif()
