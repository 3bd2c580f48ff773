#!/usr/bin/env bash
# build-initramfs.sh KERNEL_VERSION OUTPUT PROGRAM [ARGS...]
# Writes OUTPUT, an initramfs (cpio newc, gzip) that boots into a CAN test: busybox-static as
# /bin/busybox, an /init script that loads the kernel's CAN modules (can, can-raw, can-dev, vcan,
# in that order), brings up vcan0 for CAN FD (MTU 72), runs PROGRAM with ARGS and prints its exit
# status as "GRASPCTL-QEMU-EXIT: N" before powering off. With GRASPCTL_DATA_DIR set, that folder
# (the hand models, the object catalogue) goes in as /data, and the program sees
# GRASPCTL_DATA_DIR=/data. The init's first line, "GRASPCTL-QEMU: init started", tells the runner
# that the guest kernel booted. PROGRAM goes in with every shared library
# that ldd lists, and the loader, at the same paths. Exit status 77 when something it needs is
# missing (the reason on stdout), 1 on other errors.
set -euo pipefail

skip() { echo "SKIP: $*"; exit 77; }
[ $# -ge 3 ] || { echo "usage: $0 KERNEL_VERSION OUTPUT PROGRAM [ARGS...]" >&2; exit 1; }
version="$1"; output="$2"; program="$3"; shift 3

busybox=/bin/busybox
[ -x "$busybox" ] || skip "no $busybox (package busybox-static)"
if ldd "$busybox" >/dev/null 2>&1; then skip "$busybox is not statically linked (package busybox-static)"; fi
command -v cpio >/dev/null || skip "cpio is not installed"
command -v gzip >/dev/null || skip "gzip is not installed"
[ -x "$program" ] || { echo "no test program $program" >&2; exit 1; }

moddir="/lib/modules/$version/kernel"
root="$(mktemp -d)"
trap 'rm -rf "$root"' EXIT
mkdir -p "$root"/{bin,dev,proc,sys,tmp,test,lib/modules}

cp "$busybox" "$root/bin/busybox"
for applet in sh mount mkdir insmod ip poweroff cat sleep env; do
  ln -s busybox "$root/bin/$applet"
done

# the CAN modules, decompressed if the package ships them compressed
for mod in net/can/can net/can/can-raw drivers/net/can/dev/can-dev drivers/net/can/vcan; do
  name="$(basename "$mod")"
  if [ -f "$moddir/$mod.ko" ]; then
    cp "$moddir/$mod.ko" "$root/lib/modules/$name.ko"
  elif [ -f "$moddir/$mod.ko.xz" ]; then
    command -v xz >/dev/null || skip "$moddir/$mod.ko.xz needs xz to decompress"
    xz -dc "$moddir/$mod.ko.xz" > "$root/lib/modules/$name.ko"
  elif [ -f "$moddir/$mod.ko.zst" ]; then
    command -v zstd >/dev/null || skip "$moddir/$mod.ko.zst needs zstd to decompress"
    zstd -qdc "$moddir/$mod.ko.zst" > "$root/lib/modules/$name.ko"
  else
    skip "kernel module $mod.ko not found under $moddir (package linux-image-amd64)"
  fi
done

# the program and its shared libraries, at the paths ldd names
cp "$program" "$root/test/program"
ldd "$program" 2>/dev/null | while read -r line; do
  lib=""
  case "$line" in
    *"=> /"*) lib="$(echo "$line" | sed -e 's/.*=> \(\/[^ ]*\).*/\1/')" ;;
    /*) lib="$(echo "$line" | sed -e 's/^\(\/[^ ]*\).*/\1/')" ;;
  esac
  if [ -n "$lib" ]; then
    mkdir -p "$root$(dirname "$lib")"
    cp -L "$lib" "$root$lib"
  fi
done
# the loader is also found through /lib64 on x86-64
if [ -e /lib64/ld-linux-x86-64.so.2 ] && [ ! -e "$root/lib64/ld-linux-x86-64.so.2" ]; then
  mkdir -p "$root/lib64"
  cp -L /lib64/ld-linux-x86-64.so.2 "$root/lib64/"
fi

data_env=""
if [ -n "${GRASPCTL_DATA_DIR:-}" ]; then
  [ -d "$GRASPCTL_DATA_DIR" ] || { echo "GRASPCTL_DATA_DIR=$GRASPCTL_DATA_DIR is not a folder" >&2; exit 1; }
  cp -r "$GRASPCTL_DATA_DIR" "$root/data"
  data_env="GRASPCTL_DATA_DIR=/data"
fi

args=""
for a in "$@"; do args="$args '$a'"; done
cat > "$root/init" <<INIT
#!/bin/sh
echo "GRASPCTL-QEMU: init started"
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
for m in can can-raw can-dev vcan; do
  insmod /lib/modules/\$m.ko || echo "GRASPCTL-QEMU: insmod \$m failed"
done
if ip link add dev vcan0 type vcan && ip link set dev vcan0 mtu 72 && ip link set dev vcan0 up; then
  echo "GRASPCTL-QEMU: vcan0 up"
  cd /tmp
  env $data_env /test/program $args
  echo "GRASPCTL-QEMU-EXIT: \$?"
else
  echo "GRASPCTL-QEMU: could not bring up vcan0"
  echo "GRASPCTL-QEMU-EXIT: 125"
fi
poweroff -f
INIT
chmod +x "$root/init"

(cd "$root" && find . | cpio --quiet -o -H newc | gzip -1) > "$output"
