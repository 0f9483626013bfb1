# Unit and end-to-end tests of core/include/ilc/probe (the Jacobian probe), header-only like
# core/: registered with tests/core's ilc_core_test (that area is added first), label "core".
ilc_core_test(test_probe_parts test_probe_design.cpp test_jacobian_regression.cpp test_joint_move.cpp)
ilc_core_test(test_probe_jacobian_probe test_jacobian_probe.cpp test_jacobian_probe_two_camera.cpp)
