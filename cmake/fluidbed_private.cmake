# Flags for fluidbed's own tests, examples and benches only (never on the INTERFACE target).
add_library(fluidbed_private INTERFACE)
target_link_libraries(fluidbed_private INTERFACE fluidbed::fluidbed)
target_compile_options(fluidbed_private INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -fno-math-errno)  # lets GCC vectorise std::sqrt in the contact kernels (we never read errno)
if(FLUIDBED_NATIVE)
  target_compile_options(fluidbed_private INTERFACE -march=native)
endif()
if(FLUIDBED_SANITIZE)
  target_compile_options(fluidbed_private INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(fluidbed_private INTERFACE -fsanitize=address,undefined)
endif()
find_package(OpenMP)
if(OpenMP_CXX_FOUND)
  target_link_libraries(fluidbed_private INTERFACE OpenMP::OpenMP_CXX)
endif()

# Each folder examples/<name>/ with a main.cpp becomes the executable <name>.
function(fluidbed_add_program name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE fluidbed_private)
  target_compile_definitions(${name} PRIVATE FLUIDBED_EXAMPLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()
