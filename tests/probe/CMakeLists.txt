# Unit and end-to-end tests of core/include/ilc/probe (the Jacobian probe), header-only like core/.
function(ilc_probe_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ilc::core ilc_warnings GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name} PROPERTIES LABELS "core" DISCOVERY_TIMEOUT 60)
endfunction()

ilc_probe_test(test_probe_parts test_probe_design.cpp test_jacobian_regression.cpp test_joint_move.cpp)
ilc_probe_test(test_probe_jacobian_probe test_jacobian_probe.cpp)
