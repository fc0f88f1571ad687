cmake_minimum_required(VERSION 3.18)
project(hexi VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(HEXI_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-missing-field-initializers)
add_compile_definitions(_POSIX_C_SOURCE=200809L)
if(HEXI_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# HEXI_FUZZ builds the libFuzzer harnesses of fuzz/ (docs/reliability.md): clang only, every
# library instrumented for libFuzzer, ASan and UBSan. `make fuzz` configures it in build-fuzz/.
option(HEXI_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang)" OFF)
if(HEXI_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HEXI_FUZZ needs clang (CC=clang CXX=clang++ cmake ... -DHEXI_FUZZ=ON)")
  endif()
  add_compile_options(-g -fsanitize=address,undefined,fuzzer-no-link -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(embree 3 REQUIRED)
find_package(CGAL REQUIRED)
find_package(assimp REQUIRED)
find_package(LibXml2 REQUIRED)
find_package(LAPACK REQUIRED)
find_package(OpenCASCADE REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(FYAML REQUIRED IMPORTED_TARGET libfyaml)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)

# Where bundled data lives, for the executable's defaults and for tests.
set(HEXI_DATA_DIR "${CMAKE_SOURCE_DIR}/data")
set(HEXI_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared")

# One static library per module; sources are every .c/.cpp in the module's folder.
# Modules depend downwards only (docs/architecture.md):
#   app -> reports, optimise -> study -> contact, body, solver;  contact -> body, geom;  body, geom -> cad_in -> core;
#   solver -> core.
# hexi_module(NAME DEPENDS hexi modules... LIBS external libraries...) links the library to
# exactly the modules it names, and configuring fails when a source of the module includes a
# header of a module it does not name: a wrong arrow is a build error, not a convention.
function(hexi_check_includes name srcs allowed)
  foreach(src ${srcs})
    file(STRINGS "${src}" includes REGEX "^#include \"[a-z_]+/")
    foreach(line ${includes})
      string(REGEX REPLACE "^#include \"([a-z_]+)/.*" "\\1" mod "${line}")
      if(NOT mod STREQUAL name)
        list(FIND allowed "${mod}" found)
        if(found EQUAL -1)
          message(FATAL_ERROR "${src} includes ${mod}/, which module '${name}' does not depend on "
                              "(its DEPENDS in CMakeLists.txt: ${allowed}); see docs/architecture.md")
        endif()
      endif()
    endforeach()
  endforeach()
endfunction()

function(hexi_module name)
  cmake_parse_arguments(M "" "" "DEPENDS;LIBS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/${name}/*.c" "${CMAKE_SOURCE_DIR}/${name}/*.cpp")
  file(GLOB hdrs CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/${name}/*.h")
  if(srcs)
    hexi_check_includes(${name} "${srcs};${hdrs}" "${M_DEPENDS}")
    add_library(hexi_${name} STATIC ${srcs})
    target_include_directories(hexi_${name} PUBLIC "${CMAKE_SOURCE_DIR}")
    foreach(dep ${M_DEPENDS})
      target_link_libraries(hexi_${name} PUBLIC hexi_${dep})
    endforeach()
    target_link_libraries(hexi_${name} PRIVATE ${M_LIBS})
  endif()
endfunction()

hexi_module(core LIBS m)
hexi_module(cad_in DEPENDS core LIBS assimp::assimp LibXml2::LibXml2 PkgConfig::LIBZIP PkgConfig::FYAML)
hexi_module(geom DEPENDS core cad_in LIBS embree CGAL::CGAL Threads::Threads ${LAPACK_LIBRARIES})
hexi_module(solver DEPENDS core LIBS PkgConfig::IPOPT PkgConfig::CJSON glpk ${LAPACK_LIBRARIES})
# The fast recruitment path never reads errno: without it sqrt is one instruction that
# vectorises, instead of a call on an error path. The results are the same bits.
set_source_files_properties("${CMAKE_SOURCE_DIR}/solver/solver_fast.c" PROPERTIES COMPILE_OPTIONS -fno-math-errno)
hexi_module(body DEPENDS core cad_in LIBS ${LAPACK_LIBRARIES})
hexi_module(contact DEPENDS core cad_in geom body)
hexi_module(study DEPENDS core cad_in body contact solver)
hexi_module(optimise DEPENDS core study LIBS PkgConfig::NLOPT)
hexi_module(reports DEPENDS core cad_in geom body contact solver study LIBS assimp::assimp PkgConfig::CJSON)
hexi_module(bench DEPENDS core cad_in geom body contact solver study LIBS PkgConfig::CJSON)

# The executable links what app/ includes; tests and benchmarks link every module.
set(HEXI_LIBS)
foreach(m bench reports optimise study body solver geom cad_in core)
  if(TARGET hexi_${m})
    list(APPEND HEXI_LIBS hexi_${m})
  endif()
endforeach()

file(GLOB app_srcs CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/app/*.c")
file(GLOB app_hdrs CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/app/*.h")
set(HEXI_APP_DEPENDS core cad_in geom body solver study reports bench)
hexi_check_includes(app "${app_srcs};${app_hdrs}" "${HEXI_APP_DEPENDS}")
add_executable(hexi ${app_srcs})
foreach(dep ${HEXI_APP_DEPENDS})
  target_link_libraries(hexi PRIVATE hexi_${dep})
endforeach()
target_compile_definitions(hexi PRIVATE HEXI_VERSION="${PROJECT_VERSION}" HEXI_DATA_DIR="${HEXI_DATA_DIR}")
set_target_properties(hexi PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")

enable_testing()
add_subdirectory(tests)
if(HEXI_FUZZ)
  add_subdirectory(fuzz)
endif()
if(EXISTS "${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt")
  add_subdirectory(bench)
endif()
