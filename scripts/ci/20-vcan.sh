#!/usr/bin/env bash
# CI stage: the vcan suite (tests/vcan) on a real Linux SocketCAN stack. The driver and the
# firmware node run as two processes on vcan0 through every scenario; a candump -L log of the
# traffic and the guest's console are kept in build/ci-artifacts/.
#  - On a host whose kernel has CAN (vcan loads), it runs natively.
#  - Otherwise (these CI machines: socket(AF_CAN) fails), it boots Debian's linux-image-amd64
#    under qemu-system-x86_64 -accel tcg with a busybox initramfs that holds can, can-raw,
#    can-dev, vcan, the static test programs, and candump/cangen with their libraries.
# Every scenario has a timeout (45 s; a passing one takes a few seconds), the latency bench
# 120 s, and QEMU an overall one above their sum (6 x 45 + 120 s, plus the boot).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
"$root/scripts/install-packages.sh" "$root/scripts/packages/build.txt" "$root/scripts/packages/vcan.txt"

build="$root/build/ci-vcan"
artifacts="$root/build/ci-artifacts"
mkdir -p "$artifacts"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCGRASP_BUILD_VCAN=ON \
  -DCGRASP_BUILD_APPS=OFF >/dev/null
cmake --build "$build" --target vcan_node vcan_suite vcan_latency_bench -j"$(nproc)"
bin="$build/tests/firmware_bridge/vcan"
scenarios="cycle drops flood restart bad_frames bus_off foreign"
logged="cycle restart bad_frames bus_off foreign"  # flood would bury the log in cangen frames

run_native() {
  echo "vcan: this kernel has CAN; running natively on vcan0"
  ip link show vcan0 >/dev/null 2>&1 || ip link add dev vcan0 type vcan
  ip link set up vcan0
  local out="$artifacts/vcan-native.log"
  : >"$out"
  for s in $scenarios; do
    local dump=""
    if [[ " $logged " == *" $s "* ]]; then
      candump -L vcan0 >"$artifacts/vcan-candump-$s.log" &
      dump=$!
      sleep 0.2
    fi
    timeout 45 "$bin/vcan_suite" "$s" --bus vcan0 --node "$bin/vcan_node" 2>&1 | tee -a "$out" || true
    [ -n "$dump" ] && kill "$dump" && wait "$dump" 2>/dev/null || true
  done
  timeout 120 "$bin/vcan_latency_bench" --bus vcan0 --node "$bin/vcan_node" --trips 1000 2>&1 | tee -a "$out" || true
  echo "$out"
}

run_guest() {
  local kver kernel guest init
  kver=$(cd /lib/modules && for v in *; do [ -e "$v/kernel/net/can" ] && echo "$v"; done | sort -V | tail -n 1)
  kernel="/boot/vmlinuz-$kver"
  [ -n "$kver" ] && [ -r "$kernel" ] || { echo "vcan: no kernel with CAN modules (install linux-image-amd64)" >&2; exit 1; }
  echo "vcan: host kernel has no CAN; booting $kernel under QEMU (TCG)"
  guest="$build/guest"
  rm -rf "$guest" && mkdir -p "$guest"/{bin,lib/modules,proc,sys,dev,tmp}
  cp /bin/busybox "$guest/bin/"
  local m mod
  for m in drivers/net/can/dev/can-dev net/can/can net/can/can-raw drivers/net/can/vcan; do
    mod=$(ls "/lib/modules/$kver/kernel/$m".ko* | head -n 1)
    case "$mod" in
      *.xz) xz -dc "$mod" >"$guest/lib/modules/$(basename "$m").ko" ;;
      *.zst) zstd -qdc "$mod" >"$guest/lib/modules/$(basename "$m").ko" ;;
      *) cp "$mod" "$guest/lib/modules/$(basename "$m").ko" ;;
    esac
  done
  cp "$bin/vcan_node" "$bin/vcan_suite" "$bin/vcan_latency_bench" "$guest/bin/"
  # can-utils are dynamically linked: copy them with their libraries and loader.
  local tool lib
  for tool in candump cangen; do
    cp "$(command -v $tool)" "$guest/bin/"
    for lib in $(ldd "$(command -v $tool)" | grep -o '/[^ ]*'); do
      mkdir -p "$guest$(dirname "$lib")" && cp -L "$lib" "$guest$lib"
    done
  done
  cat >"$guest/init" <<GUEST
#!/bin/busybox sh
/bin/busybox --install -s /bin
mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev
for m in can-dev can can-raw vcan; do insmod /lib/modules/\$m.ko || echo "GUEST insmod \$m failed"; done
ip link add dev vcan0 type vcan && ip link set up vcan0 && echo "GUEST vcan0 up"
for s in $scenarios; do
  case " $logged " in *" \$s "*) candump -L vcan0 > /tmp/candump-\$s.log & dump=\$!; sleep 0.2;; *) dump="";; esac
  timeout 45 /bin/vcan_suite \$s --bus vcan0 --node /bin/vcan_node 2>&1
  [ -n "\$dump" ] && kill \$dump
done
timeout 120 /bin/vcan_latency_bench --bus vcan0 --node /bin/vcan_node --trips 1000 2>&1
sleep 0.2
for s in $logged; do
  echo "BEGIN-CANDUMP \$s"; cat /tmp/candump-\$s.log; echo "END-CANDUMP \$s"
done
echo GUEST-DONE
poweroff -f
GUEST
  chmod +x "$guest/init"
  (cd "$guest" && find . | cpio -o -H newc 2>/dev/null | gzip -1 >"$build/initrd.gz")
  local out="$artifacts/vcan-guest.log"
  timeout 480 qemu-system-x86_64 -accel tcg -smp 2 -m 768 -nographic -no-reboot \
    -kernel "$kernel" -initrd "$build/initrd.gz" -append "console=ttyS0 quiet panic=-1" </dev/null \
    | tr -d '\r' >"$out" || echo "vcan: QEMU ended with an error or the overall timeout" >&2
  for s in $logged; do
    sed -n "/^BEGIN-CANDUMP $s\$/,/^END-CANDUMP $s\$/p" "$out" | sed '1d;$d' >"$artifacts/vcan-candump-$s.log"
  done
  grep -q '^GUEST-DONE' "$out" || echo "vcan: the guest did not finish" >&2
  echo "$out"
}

if modprobe vcan 2>/dev/null && ip link add dev cgrasp-probe type vcan 2>/dev/null; then
  ip link del cgrasp-probe
  out=$(run_native | tail -n 1)
else
  out=$(run_guest | tail -n 1)
fi

grep -E '^(CHECK|SCENARIO|STATUS|COUNTERS|\|)' "$out" || true
failed=0
for s in $scenarios; do
  grep -q "^SCENARIO $s PASS" "$out" || { echo "vcan: scenario $s did not pass" >&2; failed=1; }
done
grep -q '^| move() -> set-point' "$out" || { echo "vcan: no latency table" >&2; failed=1; }
[ -s "$artifacts/vcan-candump-cycle.log" ] || { echo "vcan: empty candump log" >&2; failed=1; }
echo "vcan: artifacts in $artifacts ($(wc -l <"$artifacts/vcan-candump-cycle.log") frames in the cycle log)"
# The real kernel's frames against a second reading of CiA 301/402 (bad_frames is left out:
# its malformed frames on the node's identifiers are the point of that scenario).
for s in cycle restart bus_off; do
  PYTHONDONTWRITEBYTECODE=1 python3 "$root/tests/firmware_bridge/interop/canopen_log_check.py" \
    "$artifacts/vcan-candump-$s.log" --min-frames 50 || { echo "vcan: $s log breaks CiA 301/402" >&2; failed=1; }
done
exit $failed
