# Each test area owns its subdirectory; an area that does not exist yet is skipped
# at configure time (not at run time).
find_package(GTest REQUIRED)
include(GoogleTest)
foreach(area core hal sim experiment install cross firmware hil timing)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt")
    add_subdirectory(${area})
  endif()
endforeach()
