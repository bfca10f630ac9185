# shellcheck shell=bash
# Source this (or let the wrappers do it): puts the qemu-system binaries that
# scripts/install-tools.sh unpacked into .tools/qemu on PATH, with their libraries.
#   QEMU_TOOLS        the unpacked root (.tools/qemu)
#   QEMU_FIRMWARE_DIR its share/qemu (bios/firmware files; pass as -L if a machine needs one)
_smolpbd_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export QEMU_TOOLS="$_smolpbd_root/.tools/qemu"
export QEMU_FIRMWARE_DIR="$QEMU_TOOLS/usr/share/qemu"
export PATH="$QEMU_TOOLS/usr/bin:$PATH"
export LD_LIBRARY_PATH="$QEMU_TOOLS/usr/lib/x86_64-linux-gnu:$QEMU_TOOLS/lib/x86_64-linux-gnu${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
unset _smolpbd_root
