#!/usr/bin/env bash
# run-qemu-test.sh PROGRAM [ARGS...]
# Boots Debian's kernel (linux-image-amd64) under qemu with an initramfs that brings up vcan0 and
# runs PROGRAM there (see build-initramfs.sh), and reads the verdict back from the serial console.
#
# The accelerator is chosen by evidence, not by the device node: where /dev/kvm is writable, KVM
# is tried first, and a guest that has not started (its init's first line on the serial console)
# within the start deadline is a hung start; the runner then boots once more with TCG. A machine
# without a writable /dev/kvm boots with TCG alone. The runner says which accelerator it used and
# why; when no attempt starts, it says what each one printed.
#
# Environment:
#   GRASPCTL_QEMU_ACCEL=tcg|kvm     only this accelerator, no fallback
#   GRASPCTL_QEMU_START_TIMEOUT=S   the start deadline under KVM (default 20 s; a KVM that works
#                                   starts the guest's init in about a second)
#   GRASPCTL_QEMU_TCG_START_TIMEOUT=S  the start deadline under TCG (default 120 s; software
#                                   emulation on a busy 2-core machine takes about 10 s)
#   GRASPCTL_QEMU_TIMEOUT=S         the time all attempts may take together (default 200 s)
#   GRASPCTL_QEMU_KVM_DEVICE=PATH   the KVM device node (default /dev/kvm; the harness's own tests
#                                   point it at a writable file to play a machine that has one)
#
# Exit status: 0 when the program ran and passed, 1 when it failed (or no guest got as far as
# running it), 77 (skipped, the reason on stdout) when qemu, the kernel or a tool is missing. It
# never passes without the program having run and passed on the kernel's vcan0.
set -euo pipefail

skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }
[ $# -ge 1 ] || { echo "usage: $0 PROGRAM [ARGS...]" >&2; exit 1; }
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
budget_s="${GRASPCTL_QEMU_TIMEOUT:-200}"
kvm_start_s="${GRASPCTL_QEMU_START_TIMEOUT:-20}"
tcg_start_s="${GRASPCTL_QEMU_TCG_START_TIMEOUT:-120}"
kvm_device="${GRASPCTL_QEMU_KVM_DEVICE:-/dev/kvm}"
forced="${GRASPCTL_QEMU_ACCEL:-}"
start_marker='GRASPCTL-QEMU: init started'

for pair in "GRASPCTL_QEMU_TIMEOUT=$budget_s" "GRASPCTL_QEMU_START_TIMEOUT=$kvm_start_s" \
  "GRASPCTL_QEMU_TCG_START_TIMEOUT=$tcg_start_s"; do
  [[ "${pair#*=}" =~ ^[1-9][0-9]*$ ]] || fail "${pair%%=*}=${pair#*=}: expected a whole number of seconds"
done
case "$forced" in
  "" | tcg | kvm) ;;
  *) fail "GRASPCTL_QEMU_ACCEL=$forced: expected tcg or kvm (or unset, to choose by a probe)" ;;
esac

qemu="$(command -v qemu-system-x86_64 || true)"
[ -n "$qemu" ] || skip "qemu-system-x86_64 is not installed (package qemu-system-x86)"
kernel="$(ls /boot/vmlinuz-* 2>/dev/null | sort -V | tail -n 1 || true)"
[ -n "$kernel" ] && [ -r "$kernel" ] || skip "no readable kernel /boot/vmlinuz-* (package linux-image-amd64)"
version="${kernel#/boot/vmlinuz-}"
[ -d "/lib/modules/$version" ] || skip "no modules for kernel $version under /lib/modules"

work="$(mktemp -d)"
qemu_pid=""
cleanup() {
  if [ -n "$qemu_pid" ]; then kill "$qemu_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
status=0
"$here/build-initramfs.sh" "$version" "$work/initrd.gz" "$@" || status=$?
[ "$status" -eq 0 ] || exit "$status"

# the attempts, in order, and why
if [ -n "$forced" ]; then
  attempts=("$forced")
  why="GRASPCTL_QEMU_ACCEL=$forced"
elif [ -w "$kvm_device" ]; then
  attempts=(kvm tcg)
  why="$kvm_device is writable: KVM first, TCG if the guest has not started within ${kvm_start_s} s"
else
  attempts=(tcg tcg)
  why="no writable $kvm_device"
fi
echo "accelerator: ${attempts[0]} ($why)"

# milliseconds since the epoch (bash 5's EPOCHREALTIME, no process per reading)
now_ms() { local t="${EPOCHREALTIME/[.,]/}"; echo $((t / 1000)); }
seconds_since() { local ms=$(($(now_ms) - $1)); printf '%d.%d' $((ms / 1000)) $((ms % 1000 / 100)); }
start_deadline() { if [ "$1" = kvm ]; then echo "$kvm_start_s"; else echo "$tcg_start_s"; fi; }
deadline=$(($(now_ms) + budget_s * 1000))

# boot ACCEL LOG: boots the guest; its serial console goes to LOG, qemu's own messages too.
# Returns 0 when qemu ended by itself, 3 on a hung start (killed), 4 when the budget ran out.
boot() {
  local accel="$1" log="$2" started=0 begin start_s
  begin=$(now_ms)
  start_s="$(start_deadline "$accel")"
  "$qemu" -accel "$accel" -m 512 -smp 2 -nographic -no-reboot -monitor none \
    -kernel "$kernel" -initrd "$work/initrd.gz" \
    -append "console=ttyS0 quiet panic=-1" </dev/null >"$log" 2>&1 &
  qemu_pid=$!
  while kill -0 "$qemu_pid" 2>/dev/null; do
    if [ "$started" -eq 0 ] && grep -aq "$start_marker" "$log"; then started=1; fi
    if [ "$started" -eq 0 ] && [ $(($(now_ms) - begin)) -ge $((start_s * 1000)) ]; then
      kill "$qemu_pid" 2>/dev/null || true
      wait "$qemu_pid" 2>/dev/null || true
      qemu_pid=""
      return 3
    fi
    if [ "$(now_ms)" -ge "$deadline" ]; then
      kill "$qemu_pid" 2>/dev/null || true
      wait "$qemu_pid" 2>/dev/null || true
      qemu_pid=""
      return 4
    fi
    sleep 0.1
  done
  wait "$qemu_pid" 2>/dev/null || true
  qemu_pid=""
  return 0
}

# what an attempt printed, without the kernel's timestamped lines and blank lines
printed() {
  tr -d '\r' <"$1" | grep -av '^\s*$' | grep -avE '^\[ *[0-9]+\.[0-9]+\]' || true
}

tried=()
console=""
for i in "${!attempts[@]}"; do
  accel="${attempts[$i]}"
  log="$work/attempt-$i-$accel.log"
  echo "booting $kernel under qemu (-accel $accel), test program $(basename "$1")"
  begin=$(now_ms)
  result=0
  boot "$accel" "$log" || result=$?
  elapsed=$(seconds_since "$begin")
  if [ "$result" -eq 3 ]; then
    echo "hung start: -accel $accel printed nothing of the guest within $(start_deadline "$accel") s; it printed:"
    printed "$log" | tail -n 8 | sed 's/^/  | /'
    tried+=("$accel (hung start after ${elapsed} s: $(printed "$log" | tail -n 1))")
    if [ $((i + 1)) -lt ${#attempts[@]} ]; then
      echo "accelerator: ${attempts[$((i + 1))]} (falling back: -accel $accel did not start the guest)"
    fi
    continue
  fi
  printed "$log"
  if [ "$result" -eq 4 ]; then
    fail "the guest under -accel $accel did not finish within the ${budget_s} s budget"
  fi
  echo "qemu finished in ${elapsed} s under -accel $accel"
  console="$log"
  break
done
if [ -z "$console" ]; then
  fail "no guest started; tried: $(IFS=';'; echo "${tried[*]}" | sed 's/;/; /g')"
fi

tr -d '\r' <"$console" >"$work/console.txt"
verdict="$(grep -a 'GRASPCTL-QEMU-EXIT:' "$work/console.txt" | tail -n 1 | sed 's/.*GRASPCTL-QEMU-EXIT: *//' || true)"
if [ -z "$verdict" ]; then
  echo "FAIL: the test program never reported; console:"
  tail -n 40 "$work/console.txt"
  exit 1
fi
if grep -aq '\[  SKIPPED \]' "$work/console.txt"; then
  fail "tests skipped inside the machine, where vcan0 must exist"
fi
[ "$verdict" = "0" ] || fail "the test program exited with status $verdict"
grep -aq '\[  PASSED  \]' "$work/console.txt" || fail "no test passed"
echo "PASS: the test program passed on vcan0 of kernel $version (-accel $accel)"
