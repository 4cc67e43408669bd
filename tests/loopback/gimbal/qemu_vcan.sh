#!/bin/bash
# Runs a test program on real SocketCAN (vcan0) inside a QEMU guest booting Debian's own kernel,
# as in ../shared/reference/testing-real-parts.md: the guest mounts the host's root read-only over
# 9p, chroots into it and runs the program unchanged; the result comes back through a writable share.
#   qemu_vcan.sh PROGRAM CACHE_DIR [TIMEOUT_S]
# Exit: 0 the program printed PASS in the guest; 1 it failed (its output is shown); 77 skipped
# (no QEMU, no busybox, no kernel package, or the guest did not boot in time), with the reason.
# The kernel and the initramfs are cached in CACHE_DIR (under the build folder, never in git).
set -u
PROGRAM=${1:?program}
CACHE=${2:?cache dir}
TIMEOUT_S=${3:-100}
skip() { echo "SKIP: $*"; exit 77; }

command -v qemu-system-x86_64 >/dev/null || skip "qemu-system-x86_64 not installed (apt-get install qemu-system-x86)"
BUSYBOX=
for b in /bin/busybox /usr/bin/busybox; do [ -x "$b" ] && { BUSYBOX=$b; break; }; done
[ -n "$BUSYBOX" ] || skip "busybox not installed (apt-get install busybox-static)"
command -v dpkg-deb >/dev/null || skip "dpkg-deb not available"
[ -x "$PROGRAM" ] || { echo "FAIL: $PROGRAM not built"; exit 1; }
mkdir -p "$CACHE" || skip "cannot create $CACHE"
PROGRAM=$(readlink -f "$PROGRAM")
CACHE=$(cd "$CACHE" && pwd)
cd "$CACHE" || exit 1

# --- Debian's kernel ------------------------------------------------------------------------------
if ! ls kimg/boot/vmlinuz-* >/dev/null 2>&1; then
  if ! ls linux-image-*.deb >/dev/null 2>&1; then
    PKG=$(apt-cache search --names-only '^linux-image-6\.1\.0-[0-9]+-amd64$' 2>/dev/null | awk '{print $1}' | sort -V | tail -1)
    [ -n "$PKG" ] || skip "no linux-image-6.1.0-*-amd64 package known to apt (run apt-get update)"
    timeout 120 apt-get download "$PKG" >download.log 2>&1 || skip "apt-get download $PKG failed: $(tail -1 download.log)"
  fi
  rm -rf kimg && mkdir kimg && dpkg-deb -x "$(ls linux-image-*.deb | sort -V | tail -1)" kimg || skip "cannot unpack the kernel package"
fi
KERNEL=$(ls kimg/boot/vmlinuz-* | head -1)
MODDIR=$(ls -d kimg/lib/modules/* | head -1)

# --- initramfs: busybox, the modules in dependency order, /init -----------------------------------
MODULES="virtio_ring virtio_pci_modern_dev virtio_pci_legacy_dev virtio virtio_pci 9pnet 9pnet_virtio netfs fscache 9p can-dev vcan can can-raw"
if [ ! -f initrd.gz ] || [ initrd.gz -ot "$0" ]; then
  rm -rf initramfs && mkdir -p initramfs/bin initramfs/lib/modules initramfs/host initramfs/xfer
  cp "$BUSYBOX" initramfs/bin/busybox
  for m in $MODULES; do
    f=$(find "$MODDIR" -name "$m.ko" -o -name "$m.ko.xz" | head -1)
    [ -n "$f" ] || continue  # built into this kernel
    case "$f" in *.xz) xz -dc "$f" > "initramfs/lib/modules/$m.ko" ;; *) cp "$f" "initramfs/lib/modules/$m.ko" ;; esac
  done
  cat > initramfs/init <<'INIT'
#!/bin/busybox sh
/bin/busybox --install -s /bin
mount -t proc proc /proc 2>/dev/null || { mkdir -p /proc && mount -t proc proc /proc; }
mkdir -p /sys /dev && mount -t sysfs sysfs /sys && mount -t devtmpfs devtmpfs /dev
for m in MODULE_LIST; do [ -f /lib/modules/$m.ko ] && insmod /lib/modules/$m.ko; done
mount -t 9p -o trans=virtio,version=9p2000.L xfer /xfer
echo GUEST-BOOTED > /xfer/booted
ip link add dev vcan0 type vcan && ip link set vcan0 up || echo "FAIL: no vcan in the guest" > /xfer/out.txt
mount -t 9p -o trans=virtio,version=9p2000.L,ro hostroot /host
mount -t proc proc /host/proc; mount -t sysfs sysfs /host/sys; mount -t devtmpfs devtmpfs /host/dev
PROG=$(cat /xfer/program)
chroot /host "$PROG" >> /xfer/out.txt 2>&1
echo $? > /xfer/rc
sync
poweroff -f
INIT
  sed -i "s/MODULE_LIST/$MODULES/" initramfs/init
  chmod +x initramfs/init
  (cd initramfs && find . | "$BUSYBOX" cpio -o -H newc 2>/dev/null | gzip -1) > initrd.gz.tmp && mv initrd.gz.tmp initrd.gz
fi

# --- run ------------------------------------------------------------------------------------------
XFER=$(mktemp -d "$CACHE/xfer.XXXXXX")
trap 'rm -rf "$XFER"' EXIT
echo "$PROGRAM" > "$XFER/program"
timeout "$TIMEOUT_S" qemu-system-x86_64 -m 1024 -smp 2 -accel tcg,thread=multi -nographic -no-reboot \
  -kernel "$KERNEL" -initrd initrd.gz -append "console=ttyS0 quiet panic=-1 rdinit=/init" \
  -virtfs local,path=/,mount_tag=hostroot,security_model=none,readonly=on,multidevs=remap \
  -virtfs "local,path=$XFER,mount_tag=xfer,security_model=none" >"$XFER/console.log" 2>&1 </dev/null
QRC=$?
if [ ! -f "$XFER/booted" ]; then
  [ $QRC -eq 124 ] && skip "the QEMU guest did not boot within ${TIMEOUT_S} s (software emulation on a loaded machine)"
  echo "--- guest console:"; tail -20 "$XFER/console.log"
  skip "the QEMU guest did not come up (qemu exit $QRC)"
fi
cat "$XFER/out.txt" 2>/dev/null
if [ ! -f "$XFER/rc" ]; then
  echo "FAIL: the program did not finish in the guest within ${TIMEOUT_S} s (qemu exit $QRC)"
  tail -20 "$XFER/console.log"
  exit 1
fi
if [ "$(cat "$XFER/rc")" = 0 ] && grep -q '^PASS' "$XFER/out.txt"; then exit 0; fi
echo "FAIL: exit $(cat "$XFER/rc") in the guest"
exit 1
