#!/usr/bin/env bash
# test-run-qemu-test.sh CASE PROGRAM [ARGS...]
# Tests run-qemu-test.sh itself on a machine it plays with a stand-in qemu (fake/) earlier on
# PATH, so that its choice of accelerator is exercised on every machine, whatever its KVM does:
#   kvm-hangs       a writable KVM device whose KVM hangs the guest: the runner falls back to TCG
#                   (the real qemu) and the program passes on the guest's vcan0
#   nothing-starts  every accelerator hangs: the runner fails, naming each attempt and its output
#   no-kvm          no KVM device: TCG only, KVM never tried
#   forced-kvm      GRASPCTL_QEMU_ACCEL=kvm: KVM only, no fallback, even without the device
#   bad-accel       GRASPCTL_QEMU_ACCEL=xen: refused before any boot
# Exit status 0 when the runner behaved so, 1 when not, 77 when the runner skipped (no kernel).
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 CASE PROGRAM [ARGS...]" >&2; exit 1; }
case_name="$1"
shift
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
real_qemu="$(command -v qemu-system-x86_64 || true)"
[ -n "$real_qemu" ] || { echo "SKIP: qemu-system-x86_64 is not installed"; exit 77; }

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
touch "$work/kvm"
export PATH="$here/fake:$PATH" FAKE_QEMU_REAL="$real_qemu" FAKE_QEMU_CALLS="$work/calls"
export GRASPCTL_QEMU_KVM_DEVICE="$work/kvm" GRASPCTL_QEMU_START_TIMEOUT=3 GRASPCTL_QEMU_TCG_START_TIMEOUT=3
unset GRASPCTL_QEMU_ACCEL FAKE_QEMU_HANG
case "$case_name" in
  kvm-hangs) export GRASPCTL_QEMU_START_TIMEOUT=20 GRASPCTL_QEMU_TCG_START_TIMEOUT=120 ;;
  nothing-starts) export FAKE_QEMU_HANG=all ;;
  no-kvm) export FAKE_QEMU_HANG=all GRASPCTL_QEMU_KVM_DEVICE="$work/no-such-device" ;;
  forced-kvm) export GRASPCTL_QEMU_ACCEL=kvm GRASPCTL_QEMU_KVM_DEVICE="$work/no-such-device" ;;
  bad-accel) export GRASPCTL_QEMU_ACCEL=xen ;;
  *) echo "unknown case $case_name" >&2; exit 1 ;;
esac

status=0
"$here/run-qemu-test.sh" "$@" >"$work/out" 2>&1 || status=$?
cat "$work/out"
[ "$status" -ne 77 ] || exit 77
calls="$(tr '\n' ' ' <"$work/calls" 2>/dev/null || true)"
echo "-- runner exit status $status; qemu called with: ${calls:-nothing}"

failed=0
expect_status() { [ "$status" -eq "$1" ] || { echo "MISMATCH: exit status $status, expected $1"; failed=1; }; }
expect_calls() { [ "$calls" = "$1" ] || { echo "MISMATCH: qemu called with '$calls', expected '$1'"; failed=1; }; }
expect_text() {
  grep -qF -- "$1" "$work/out" || { echo "MISMATCH: the output lacks: $1"; failed=1; }
}
case "$case_name" in
  kvm-hangs)
    expect_status 0
    expect_calls "kvm tcg "
    expect_text "accelerator: kvm ($work/kvm is writable"
    expect_text "hung start: -accel kvm printed nothing of the guest within 20 s"
    expect_text "accelerator: tcg (falling back: -accel kvm did not start the guest)"
    expect_text "GRASPCTL-QEMU: vcan0 up"
    expect_text "PASS: the test program passed on vcan0"
    expect_text "(-accel tcg)"
    ;;
  nothing-starts)
    expect_status 1
    expect_calls "kvm tcg "
    expect_text "FAIL: no guest started; tried: kvm (hung start after"
    expect_text "tcg (hung start after"
    expect_text "Booting from ROM..."
    expect_text "CPUID.01H:ECX.pni"
    ;;
  no-kvm)
    expect_status 1
    expect_calls "tcg tcg "
    expect_text "accelerator: tcg (no writable $work/no-such-device)"
    ;;
  forced-kvm)
    expect_status 1
    expect_calls "kvm "
    expect_text "accelerator: kvm (GRASPCTL_QEMU_ACCEL=kvm)"
    expect_text "FAIL: no guest started; tried: kvm (hung start"
    ;;
  bad-accel)
    expect_status 1
    expect_calls ""
    expect_text "GRASPCTL_QEMU_ACCEL=xen: expected tcg or kvm"
    ;;
esac
[ "$failed" -eq 0 ] && echo "OK: $case_name"
exit "$failed"
