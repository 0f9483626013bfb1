# hal/: CAN frames and buses, the CANopen dictionary and its codecs, and the
# CANopen layer (include/ilc/canopen: master, slaves, the cell as the cycle
# executor's hardware). Written like embedded code: no exceptions, no
# allocation per frame.
#
# Two parts in one target:
#   portable  frames, codecs, dictionary, the CANopen layer and the in-image bus
#             (StaticMedium): builds for bare metal (the cortex-m4 preset) as well;
#   hosted    the Linux side: clocks, the in-process loopback bus (threads),
#             candump logs and their checker, SocketCAN (Linux only).
set(ILC_HAL_SOURCES
  src/can_frame.cpp
  src/error_frame.cpp
  src/nmt_codec.cpp
  src/sync_codec.cpp
  src/heartbeat_codec.cpp
  src/emcy_codec.cpp
  src/drive_setpoint_codec.cpp
  src/drive_feedback_codec.cpp
  src/cia402_pdo_codec.cpp
  src/camera_codec.cpp
  src/camera_feature_assembler.cpp
  src/trial_codec.cpp
  src/message_id.cpp
  src/node_filters.cpp
  src/canopen/heartbeat_consumer.cpp
  src/canopen/pdo_collector.cpp
  src/canopen/master.cpp
  src/canopen/drive_slave.cpp
  src/canopen/camera_slave.cpp
  src/canopen/sdo_server.cpp
  src/canopen/sdo_client.cpp
  src/canopen/sdo_request_queue.cpp
  src/canopen/pdo_channel.cpp)
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  set(ILC_HAL_HOSTED OFF)
else()
  set(ILC_HAL_HOSTED ON)
  list(APPEND ILC_HAL_SOURCES
    src/clock.cpp
    src/loopback_bus.cpp
    src/candump_format.cpp
    src/candump_reader.cpp
    src/canopen/describe.cpp
    src/canopen/log_check.cpp
    src/canopen/cell_file.cpp
    src/logging_bus.cpp)
endif()
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  list(APPEND ILC_HAL_SOURCES src/socketcan_bus.cpp)
  set(ILC_HAL_HAS_SOCKETCAN ON)
else()
  set(ILC_HAL_HAS_SOCKETCAN OFF)
endif()
set(ILC_HAL_HAS_SOCKETCAN ${ILC_HAL_HAS_SOCKETCAN} CACHE INTERNAL "hal/ was built with the SocketCAN backend")
set(ILC_HAL_HOSTED ${ILC_HAL_HOSTED} CACHE INTERNAL "hal/ was built with its hosted (OS) part")

add_library(ilc_hal STATIC ${ILC_HAL_SOURCES})
add_library(ilc::hal ALIAS ilc_hal)
set_target_properties(ilc_hal PROPERTIES EXPORT_NAME hal)
if(ILC_HAL_HOSTED)
  set_target_properties(ilc_hal PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()
target_include_directories(ilc_hal PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(ilc_hal PUBLIC cxx_std_20)
# The one time type (ilc/loop/loop_time.hpp) and the loop vocabulary come from core/.
target_link_libraries(ilc_hal PUBLIC ilc::core)
target_compile_definitions(ilc_hal PUBLIC $<$<BOOL:${ILC_HAL_HAS_SOCKETCAN}>:ILC_HAL_HAS_SOCKETCAN=1>)
# Warnings only while building this project (ilc_warnings is not exported).
target_link_libraries(ilc_hal PRIVATE $<BUILD_INTERFACE:ilc_warnings>)
if(ILC_HAL_HOSTED)
  # LoggingBus writes its log from a drain thread of its own (logging_bus.hpp).
  find_package(Threads REQUIRED)
  target_link_libraries(ilc_hal PUBLIC Threads::Threads)
endif()

# The Linux side of the cycle loop (ilc::timing): CLOCK_MONOTONIC with absolute
# clock_nanosleep, the real-time set-up (mlockall, SCHED_FIFO, affinity, PM QoS)
# with its reports, and the log-ring drain thread (log_drain.hpp).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  find_package(Threads REQUIRED)
  add_library(ilc_timing STATIC src/timing/monotonic_clock.cpp src/timing/realtime_setup.cpp)
  add_library(ilc::timing ALIAS ilc_timing)
  target_include_directories(ilc_timing PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(ilc_timing PUBLIC ilc::core Threads::Threads PRIVATE ilc_warnings)
endif()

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
