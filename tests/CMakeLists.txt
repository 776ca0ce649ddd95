# One folder per component; each owns its CMakeLists.txt and registers its tests with CTest.
include(GoogleTest)
foreach(dir engine analysis server client web slurm)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
