# tools/: the programs users run. Scripts (test, demo, bench, vcan-*) live
# beside this file; each program has its own directory.
foreach(program bench_step experiment train sim_node timing)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${program}/CMakeLists.txt")
    add_subdirectory(${program})
  endif()
endforeach()
