# hal/: CAN frames, bus interface and backends (in-process loopback; SocketCAN on
# Linux), candump logs, and the CANopen message dictionary of the experiment.
# Host-side, but written like embedded code: no exceptions on the frame, codec and
# bus paths, no allocation per frame.
set(ILC_HAL_SOURCES
  src/can_frame.cpp
  src/clock.cpp
  src/error_frame.cpp
  src/loopback_bus.cpp
  src/candump_format.cpp
  src/candump_reader.cpp
  src/nmt_codec.cpp
  src/sync_codec.cpp
  src/heartbeat_codec.cpp
  src/emcy_codec.cpp
  src/drive_setpoint_codec.cpp
  src/drive_feedback_codec.cpp
  src/camera_codec.cpp
  src/camera_feature_assembler.cpp
  src/trial_codec.cpp
  src/message_id.cpp
  src/node_filters.cpp
  src/heartbeat_monitor.cpp
  src/nmt_state_machine.cpp
  src/nmt_state_tracker.cpp)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  list(APPEND ILC_HAL_SOURCES src/socketcan_bus.cpp)
  set(ILC_HAL_HAS_SOCKETCAN ON)
else()
  set(ILC_HAL_HAS_SOCKETCAN OFF)
endif()
set(ILC_HAL_HAS_SOCKETCAN ${ILC_HAL_HAS_SOCKETCAN} CACHE INTERNAL "hal/ was built with the SocketCAN backend")

add_library(ilc_hal STATIC ${ILC_HAL_SOURCES})
add_library(ilc::hal ALIAS ilc_hal)
set_target_properties(ilc_hal PROPERTIES EXPORT_NAME hal POSITION_INDEPENDENT_CODE ON)
target_include_directories(ilc_hal PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(ilc_hal PUBLIC cxx_std_20)
target_compile_definitions(ilc_hal PUBLIC $<$<BOOL:${ILC_HAL_HAS_SOCKETCAN}>:ILC_HAL_HAS_SOCKETCAN=1>)
# Warnings only while building this project (ilc_warnings is not exported).
target_link_libraries(ilc_hal PRIVATE $<BUILD_INTERFACE:ilc_warnings>)

# Persistent storage of the learned state: the A/B slot store over a flash
# region (portable, builds for bare metal) and, on Linux, atomic file
# replacement. Between trials only; never on the cycle path.
set(ILC_STORAGE_SOURCES src/storage/ab_slot_store.cpp)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  list(APPEND ILC_STORAGE_SOURCES src/storage/atomic_file_store.cpp)
endif()
add_library(ilc_storage STATIC ${ILC_STORAGE_SOURCES})
add_library(ilc::storage ALIAS ilc_storage)
target_include_directories(ilc_storage PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(ilc_storage PUBLIC ilc::core PRIVATE $<BUILD_INTERFACE:ilc_warnings>)
