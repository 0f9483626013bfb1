# Hardware-in-the-loop style tests that need real SocketCAN. Placeholder
# owned by the vcan-VM helper until the HIL owner takes this file over:
# keep the vm_smoke subdirectory when adding others.
add_subdirectory(vm_smoke)
