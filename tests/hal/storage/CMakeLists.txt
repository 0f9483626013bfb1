# The learned state's storage: A/B slots on (emulated) flash with torn writes,
# and atomic file replacement with a full disk and SIGKILL mid-save.
add_executable(test_hal_storage test_ab_slot_store.cpp $<$<PLATFORM_ID:Linux>:test_atomic_file_store.cpp>)
target_link_libraries(test_hal_storage PRIVATE ilc::storage ilc_warnings GTest::gtest_main)
gtest_discover_tests(test_hal_storage TEST_PREFIX "hal." PROPERTIES LABELS "hal" DISCOVERY_TIMEOUT 60)
