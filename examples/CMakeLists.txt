# Each examples/<name>/main.cpp is the driver <name>.
file(GLOB _examples LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_dir ${_examples})
  if(IS_DIRECTORY ${_dir} AND EXISTS ${_dir}/main.cpp)
    get_filename_component(_name ${_dir} NAME)
    fluidbed_add_program(${_name} ${_dir}/main.cpp)
  endif()
endforeach()
