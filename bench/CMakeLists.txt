# bench/*.cpp: standalone benchmark drivers bench_<name> (they print figures and a JSON line).
# bench/micro/*.cpp: Google Benchmark microbenchmarks micro_<name> (Debian libbenchmark-dev).
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(_src ${_benches})
  get_filename_component(_name ${_src} NAME_WE)
  fluidbed_add_program(bench_${_name} ${_src})
endforeach()

find_package(benchmark QUIET)
file(GLOB _micro CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/micro/*.cpp)
if(benchmark_FOUND)
  foreach(_src ${_micro})
    get_filename_component(_name ${_src} NAME_WE)
    fluidbed_add_program(micro_${_name} ${_src})
    target_link_libraries(micro_${_name} PRIVATE benchmark::benchmark_main)
  endforeach()
elseif(_micro)
  message(STATUS "fluidbed: Google Benchmark not found, microbenchmarks skipped (apt-get install libbenchmark-dev)")
endif()
