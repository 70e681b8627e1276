cmake_minimum_required(VERSION 3.18)
project(srmesh VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(SRM_WERROR "Treat warnings as errors" OFF)
option(SRM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SRM_BUILD_TESTS "Build the tests" ON)
option(SRM_FUZZ "Build the libFuzzer harnesses (needs clang)" OFF)

include(GNUInstallDirs)

set(SRM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes)
if(SRM_WERROR)
  list(APPEND SRM_WARNINGS -Werror)
endif()
add_compile_options(${SRM_WARNINGS})
add_compile_definitions(_POSIX_C_SOURCE=200809L)
if(SRM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- dependencies (Debian packages; see DESIGN.md §4 and scripts/install-deps.sh) ----
find_package(OpenMP REQUIRED COMPONENTS C)
find_path(SUITESPARSE_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(UMFPACK_LIB umfpack REQUIRED)
find_library(CHOLMOD_LIB cholmod REQUIRED)
find_library(KLU_LIB klu REQUIRED)
find_library(AMD_LIB amd REQUIRED)
find_library(SUITESPARSECONFIG_LIB suitesparseconfig REQUIRED)
find_path(LBFGS_INCLUDE_DIR lbfgs.h REQUIRED)
find_library(LBFGS_LIB lbfgs REQUIRED)
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
find_library(MATH_LIB m)

set(SRM_DEP_LIBS ${UMFPACK_LIB} ${KLU_LIB} ${CHOLMOD_LIB} ${AMD_LIB} ${SUITESPARSECONFIG_LIB}
    ${LBFGS_LIB} OpenMP::OpenMP_C ${MATH_LIB})

# ---- the library: every .c under src/ (one file per stage or algorithm) ----
file(GLOB_RECURSE SRM_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.c)

add_library(srmesh_obj OBJECT ${SRM_SOURCES})
set_target_properties(srmesh_obj PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(srmesh_obj PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_SOURCE_DIR}/src ${SUITESPARSE_INCLUDE_DIR} ${LBFGS_INCLUDE_DIR} ${STB_INCLUDE_DIR})
target_link_libraries(srmesh_obj PRIVATE OpenMP::OpenMP_C)

add_library(srmesh_static STATIC $<TARGET_OBJECTS:srmesh_obj>)
set_target_properties(srmesh_static PROPERTIES OUTPUT_NAME srmesh)
target_include_directories(srmesh_static PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(srmesh_static PUBLIC ${SRM_DEP_LIBS})

add_library(srmesh_shared SHARED $<TARGET_OBJECTS:srmesh_obj>)
set_target_properties(srmesh_shared PROPERTIES OUTPUT_NAME srmesh
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(srmesh_shared PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(srmesh_shared PRIVATE ${SRM_DEP_LIBS})

# ---- the command-line tool ----
file(GLOB SRM_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tools/srmesh/*.c)
add_executable(srmesh ${SRM_TOOL_SOURCES})
target_include_directories(srmesh PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/tools/srmesh)
target_link_libraries(srmesh PRIVATE srmesh_static)

# ---- tests ----
if(SRM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(SRM_FUZZ)
  # instrument the library for libFuzzer and the sanitizers; whoever links it gets the runtimes
  target_compile_options(srmesh_obj PRIVATE -fsanitize=fuzzer-no-link,address,undefined
    -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(srmesh_static INTERFACE -fsanitize=address,undefined)
  target_link_options(srmesh_shared PRIVATE -fsanitize=address,undefined)
  add_subdirectory(fuzz)
endif()

# ---- install: library, header, pkg-config, CMake package ----
install(TARGETS srmesh_static srmesh_shared srmesh EXPORT srmeshTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES include/srmesh.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# prefix relative to the .pc file, so `cmake --install --prefix DIR` gives a working file
file(RELATIVE_PATH SRM_PC_TO_PREFIX "/root/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/root")
configure_file(cmake/srmesh.pc.in ${CMAKE_BINARY_DIR}/srmesh.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/srmesh.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(EXPORT srmeshTargets NAMESPACE srmesh:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/srmesh)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/srmeshConfig.cmake.in ${CMAKE_BINARY_DIR}/srmeshConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/srmesh)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/srmeshConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/srmeshConfig.cmake ${CMAKE_BINARY_DIR}/srmeshConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/srmesh)
