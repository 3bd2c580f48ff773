#!/usr/bin/env bash
# run-qemu-test.sh PROGRAM [ARGS...]
# Boots Debian's kernel (linux-image-amd64) under qemu with an initramfs that brings up vcan0 and
# runs PROGRAM there (see build-initramfs.sh), and reads the verdict back from the serial console.
# Exit status: 0 when the program ran and passed, 1 when it failed (or the machine did not get
# as far as running it), 77 (skipped, the reason on stdout) when qemu, the kernel or a tool is
# missing. It never passes without the program having run and passed on the kernel's vcan0.
set -euo pipefail

skip() { echo "SKIP: $*"; exit 77; }
[ $# -ge 1 ] || { echo "usage: $0 PROGRAM [ARGS...]" >&2; exit 1; }
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
timeout_s="${GRASPCTL_QEMU_TIMEOUT:-170}"

qemu="$(command -v qemu-system-x86_64 || true)"
[ -n "$qemu" ] || skip "qemu-system-x86_64 is not installed (package qemu-system-x86)"
kernel="$(ls /boot/vmlinuz-* 2>/dev/null | sort -V | tail -n 1 || true)"
[ -n "$kernel" ] && [ -r "$kernel" ] || skip "no readable kernel /boot/vmlinuz-* (package linux-image-amd64)"
version="${kernel#/boot/vmlinuz-}"
[ -d "/lib/modules/$version" ] || skip "no modules for kernel $version under /lib/modules"

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
status=0
"$here/build-initramfs.sh" "$version" "$work/initrd.gz" "$@" || status=$?
[ "$status" -eq 0 ] || exit "$status"

accel=(-accel tcg)
if [ -w /dev/kvm ]; then accel=(-accel kvm -accel tcg); fi
echo "booting $kernel under qemu (${accel[*]}), test program $(basename "$1")"
start=$(date +%s.%N)
qemu_status=0
timeout "$timeout_s" "$qemu" "${accel[@]}" -m 512 -smp 2 -nographic -no-reboot -monitor none \
  -kernel "$kernel" -initrd "$work/initrd.gz" \
  -append "console=ttyS0 quiet panic=-1" </dev/null >"$work/console.log" 2>&1 || qemu_status=$?
end=$(date +%s.%N)
tr -d '\r' <"$work/console.log" >"$work/console.txt"
grep -v '^\s*$' "$work/console.txt" | grep -vE '^\[ *[0-9]+\.[0-9]+\]' || true
echo "qemu finished in $(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }') s (status $qemu_status)"

if [ "$qemu_status" -eq 124 ]; then
  echo "FAIL: qemu did not finish within ${timeout_s} s"
  exit 1
fi
verdict="$(grep -a 'GRASPCTL-QEMU-EXIT:' "$work/console.txt" | tail -n 1 | sed 's/.*GRASPCTL-QEMU-EXIT: *//' || true)"
if [ -z "$verdict" ]; then
  echo "FAIL: the test program never reported (boot failed?); console:"
  tail -n 40 "$work/console.txt"
  exit 1
fi
if grep -aq '\[  SKIPPED \]' "$work/console.txt"; then
  echo "FAIL: tests skipped inside the machine, where vcan0 must exist"
  exit 1
fi
if [ "$verdict" != "0" ]; then
  echo "FAIL: the test program exited with status $verdict"
  exit 1
fi
grep -aq '\[  PASSED  \]' "$work/console.txt" || { echo "FAIL: no test passed"; exit 1; }
echo "PASS: the test program passed on vcan0 of kernel $version"
