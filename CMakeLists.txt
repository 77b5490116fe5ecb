cmake_minimum_required(VERSION 3.16)

file(READ "${CMAKE_CURRENT_SOURCE_DIR}/include/fluidbed/version.hpp" _fb_version_header)
string(REGEX MATCH "FLUIDBED_VERSION_MAJOR ([0-9]+)" _ "${_fb_version_header}")
set(_fb_major ${CMAKE_MATCH_1})
string(REGEX MATCH "FLUIDBED_VERSION_MINOR ([0-9]+)" _ "${_fb_version_header}")
set(_fb_minor ${CMAKE_MATCH_1})
string(REGEX MATCH "FLUIDBED_VERSION_PATCH ([0-9]+)" _ "${_fb_version_header}")
set(_fb_patch ${CMAKE_MATCH_1})

project(fluidbed VERSION ${_fb_major}.${_fb_minor}.${_fb_patch} LANGUAGES CXX)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  set(FLUIDBED_TOP_LEVEL ON)
else()
  set(FLUIDBED_TOP_LEVEL OFF)
endif()

option(FLUIDBED_BUILD_TESTS "Build the fluidbed test suite" ${FLUIDBED_TOP_LEVEL})
option(FLUIDBED_BUILD_EXAMPLES "Build the fluidbed example drivers" ${FLUIDBED_TOP_LEVEL})
option(FLUIDBED_BUILD_BENCH "Build the fluidbed benchmarks" ${FLUIDBED_TOP_LEVEL})
option(FLUIDBED_NATIVE "Compile our own drivers, tests and benches with -march=native" ON)
option(FLUIDBED_HEADER_CHECK "Compile every public header alone (a build-time test)" ON)
option(FLUIDBED_SANITIZE "Build our own targets with AddressSanitizer + UBSan" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
include(GNUInstallDirs)

# The library: headers only, nothing forced on the consumer beyond C++17 and Eigen.
add_library(fluidbed INTERFACE)
add_library(fluidbed::fluidbed ALIAS fluidbed)
target_compile_features(fluidbed INTERFACE cxx_std_17)
target_include_directories(fluidbed INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fluidbed INTERFACE Eigen3::Eigen)

include(CMakePackageConfigHelpers)
install(DIRECTORY include/fluidbed DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS fluidbed EXPORT fluidbedTargets)
install(EXPORT fluidbedTargets NAMESPACE fluidbed::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fluidbed)
configure_package_config_file(cmake/fluidbedConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/fluidbedConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fluidbed)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fluidbedConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fluidbedConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/fluidbedConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fluidbed)

if(FLUIDBED_BUILD_TESTS OR FLUIDBED_BUILD_EXAMPLES OR FLUIDBED_BUILD_BENCH)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  include(cmake/fluidbed_private.cmake)
endif()

if(FLUIDBED_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FLUIDBED_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(FLUIDBED_BUILD_BENCH)
  add_subdirectory(bench)
endif()
