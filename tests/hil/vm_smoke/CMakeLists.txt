# Smoke test of real SocketCAN through tools/with-vcan: on a host without
# vcan it boots the QEMU VM of tools/vcan-vm (docs/vcan-vm.md), so it is
# labelled "vm" (seconds to a minute; the first run downloads the kernel).
set(ILC_VM_SMOKE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
set(ILC_WITH_VCAN "${PROJECT_SOURCE_DIR}/tools/with-vcan")

add_test(NAME hil.vm_smoke.candump_roundtrip
  COMMAND bash "${ILC_VM_SMOKE_DIR}/run_vm_smoke.sh" "${ILC_WITH_VCAN}"
          "${CMAKE_CURRENT_BINARY_DIR}/candump_roundtrip" --timeout 300)
set_tests_properties(hil.vm_smoke.candump_roundtrip PROPERTIES
  LABELS "vm;hil"
  TIMEOUT 420)

# tools/vcan-vm from a checkout reached through a symlink under /tmp (hidden in the VM).
add_test(NAME hil.vm_smoke.symlinked_checkout
  COMMAND bash "${ILC_VM_SMOKE_DIR}/symlinked_checkout.sh" "${PROJECT_SOURCE_DIR}" --timeout 300)
set_tests_properties(hil.vm_smoke.symlinked_checkout PROPERTIES LABELS "vm;hil" TIMEOUT 660)

# The log checker must reject wrong logs, or the smoke test could not fail.
# It runs on the host alone (no vcan, no VM): label "cell".
add_test(NAME hil.vm_smoke.checker_rejects_bad_logs
  COMMAND bash "${ILC_VM_SMOKE_DIR}/test_checker.sh")
set_tests_properties(hil.vm_smoke.checker_rejects_bad_logs PROPERTIES LABELS "cell")
