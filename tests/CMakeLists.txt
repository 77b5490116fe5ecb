# Test layout: tests/unit/<family>/*.cpp -> one executable unit_<family>;
# tests/physics/*.cpp -> one executable per file. Catch2 cases are discovered by ctest.
# Cases tagged [long] are left out of the default run and gathered in one ctest
# test per executable with the label "long" (run them with: ctest -L long).
find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(fluidbed_catch_main OBJECT catch_main.cpp)
target_link_libraries(fluidbed_catch_main PUBLIC Catch2::Catch2 fluidbed_private)

function(fluidbed_add_test_executable name)
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:fluidbed_catch_main>)
  target_link_libraries(${name} PRIVATE Catch2::Catch2 fluidbed_private)
  target_compile_definitions(${name} PRIVATE
    FLUIDBED_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FLUIDBED_BINARY_DIR="${PROJECT_BINARY_DIR}")
  catch_discover_tests(${name} TEST_SPEC "~[long]" PROPERTIES TIMEOUT 900)
  add_test(NAME ${name}_long COMMAND ${name} "[long]")
  set_tests_properties(${name}_long PROPERTIES LABELS long TIMEOUT 7200)
endfunction()

file(GLOB _families LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*)
foreach(_dir ${_families})
  if(IS_DIRECTORY ${_dir})
    file(GLOB _sources CONFIGURE_DEPENDS ${_dir}/*.cpp)
    if(_sources)
      get_filename_component(_family ${_dir} NAME)
      fluidbed_add_test_executable(unit_${_family} ${_sources})
    endif()
  endif()
endforeach()

file(GLOB _physics CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/physics/*.cpp)
foreach(_src ${_physics})
  get_filename_component(_name ${_src} NAME_WE)
  fluidbed_add_test_executable(physics_${_name} ${_src})
endforeach()

# Every public header compiles on its own: one translation unit per header, at -O0 (nothing
# is instantiated, so optimising buys nothing but build time).
if(FLUIDBED_HEADER_CHECK)
  file(GLOB_RECURSE _headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/include
       ${PROJECT_SOURCE_DIR}/include/fluidbed/*.hpp)
  set(_header_tus)
  foreach(_h ${_headers})
    string(MAKE_C_IDENTIFIER ${_h} _id)
    set(_tu ${CMAKE_CURRENT_BINARY_DIR}/header_check/${_id}.cpp)
    file(CONFIGURE OUTPUT ${_tu} CONTENT "#include <${_h}>\n#include <${_h}>\n")
    list(APPEND _header_tus ${_tu})
  endforeach()
  add_library(fluidbed_header_check OBJECT ${_header_tus})
  target_link_libraries(fluidbed_header_check PRIVATE fluidbed_private)
  target_compile_options(fluidbed_header_check PRIVATE -O0)
endif()

# The installed package works for a consumer: install to a scratch prefix, then
# configure and build tests/consumer against it with find_package(fluidbed).
add_test(NAME package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DFLUIDBED_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DSCRATCH_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_scratch
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(package_consumer PROPERTIES TIMEOUT 600)

# Every example driver also runs as a short smoke test (tiny inputs), plus rejection of bad options.
if(FLUIDBED_BUILD_EXAMPLES)
  set(_smoke ${CMAKE_CURRENT_BINARY_DIR}/smoke)
  file(MAKE_DIRECTORY ${_smoke})
  add_test(NAME example_two_particle_collision COMMAND two_particle_collision --speed 0.1)
  add_test(NAME example_table6_check COMMAND table6 --check)
  add_test(NAME example_gas_column_acoustics
           COMMAND gas_column_acoustics --length 0.5 --cells 50 --periods 3 --output ${_smoke}/gas_probe.csv)
  add_test(NAME example_settle_bed
           COMMAND settle_bed --particles 400 --width 0.9e-3 --height 4e-3 --out ${_smoke}/settle_bed)
  add_test(NAME example_sound_wave_bed
           COMMAND sound_wave_bed --particles 1500 --cells-y 30 --ramp-time 0.0005 --fluidize-time 0.002
                   --record-time 0.001 --probe-every 5 --threads 1 --quiet --out ${_smoke}/sound_wave)
  add_test(NAME example_rejects_unknown_option COMMAND sound_wave_bed --no-such-option)
  add_test(NAME example_rejects_malformed_number COMMAND sound_wave_bed --dt 1e-7x)
  add_test(NAME example_rejects_out_of_range COMMAND sound_wave_bed --particle-density -5)
  # A restarted run (from the settled bed and from the fluidized checkpoint) writes the same probes.
  add_test(NAME example_sound_wave_bed_restart
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_restart_probes.sh $<TARGET_FILE:sound_wave_bed> ${_smoke}/sound_wave_restart)
  # A run that goes unstable (dt above the limit, set-up guard switched off) stops with step,
  # entity and quantity, exit 4, and leaves *_aborted.vtk; the same dt with the guard on is refused.
  add_test(NAME example_sound_wave_bed_abort
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_run_abort.sh $<TARGET_FILE:sound_wave_bed> ${_smoke}/sound_wave_abort)
  set_tests_properties(example_sound_wave_bed_restart example_sound_wave_bed_abort PROPERTIES TIMEOUT 900)
  # Table 2 case 1 end to end against issue 5's targets (about an hour on 2 cores: label "long",
  # left out of the default run; ctest -L long -R case1). A second run restarts from the settle.
  add_test(NAME example_sound_wave_case1
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_sound_wave_case.sh 1 $<TARGET_FILE:sound_wave_bed>
                   ${_smoke}/sound_wave_case1 --quiet)
  set_tests_properties(example_sound_wave_case1 PROPERTIES LABELS long TIMEOUT 10800)
  set_tests_properties(example_rejects_unknown_option example_rejects_malformed_number example_rejects_out_of_range
                       PROPERTIES WILL_FAIL TRUE)
  set_tests_properties(example_two_particle_collision example_table6_check example_gas_column_acoustics
                       example_settle_bed example_sound_wave_bed PROPERTIES TIMEOUT 600)
endif()

# The stability sweep bench in its smoke form (a few CPU seconds; figures, never pass/fail on time).
if(FLUIDBED_BUILD_BENCH)
  add_test(NAME bench_stability_sweep_quick COMMAND bench_stability_sweep --quick)
  set_tests_properties(bench_stability_sweep_quick PROPERTIES TIMEOUT 300)
endif()
