#!/usr/bin/env bash
# Installs what scripts/target-matrix.sh needs, on a fresh Debian 12 machine, as root.
# Idempotent: a second run only checks. Quiet on success apart from one line per step.
#
#   rustup targets  thumbv7em-none-eabihf thumbv6m-none-eabi thumbv7m-none-eabi
#                   riscv32imac-unknown-none-elf wasm32-unknown-unknown aarch64-unknown-linux-gnu
#                   i686-unknown-linux-gnu i586-unknown-linux-gnu s390x-unknown-linux-gnu
#                   riscv64gc-unknown-linux-gnu powerpc64le-unknown-linux-gnu
#   rustup          llvm-tools (llvm-size for the footprint check)
#   apt             gcc cross linkers with their C libraries (sysroots) for aarch64, i686 (also
#                   links i586), s390x, riscv64 and powerpc64le; llvm; gcc-arm-none-eabi (the C
#                   firmware of scripts/ffi.sh); nodejs and python3 only if
#                   the machine has no node / python3
#   .tools/qemu-user  qemu-user 10.0.2 (static binaries: qemu-aarch64, -s390x, -riscv64,
#                   -ppc64le), the one version the matrix trusts, unpacked from bookworm-backports'
#                   .deb (checked by its SHA-256). Debian 12's own qemu-user 7.2 miscomputes an
#                   s390x float multiply (MDEBR, fixed upstream in 2023), so it is not used.
#   .tools/qemu     qemu-system-arm and qemu-system-riscv32, unpacked from Debian's .debs
#
# Why .tools/qemu: Debian 12's qemu-system-{arm,misc} (7.2) cannot be installed next to the
# image's qemu-utils from backports (10.x: "Breaks: qemu-system-common (< 1:8.0)"). So we ask apt
# which packages it would install if qemu-utils were absent (a copy of dpkg's status file without
# it), download exactly those .debs into .tools/debs and `dpkg -x` them into .tools/qemu.
# scripts/qemu-system-arm and scripts/qemu-system-riscv32 run them with the right LD_LIBRARY_PATH.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
TOOLS="$ROOT/.tools"
TARGETS=(thumbv7em-none-eabihf thumbv6m-none-eabi thumbv7m-none-eabi
         riscv32imac-unknown-none-elf wasm32-unknown-unknown aarch64-unknown-linux-gnu
         i686-unknown-linux-gnu i586-unknown-linux-gnu s390x-unknown-linux-gnu
         riscv64gc-unknown-linux-gnu powerpc64le-unknown-linux-gnu)
# llvm: llvm-dwarfdump for scripts/size-report.sh (rustup's llvm-tools does not ship it).
# gcc-arm-none-eabi: the C firmware of the C ABI (scripts/ffi.sh; freestanding, so no newlib).
APT_PKGS=(gcc-aarch64-linux-gnu libc6-dev-arm64-cross gcc-i686-linux-gnu libc6-dev-i386-cross
          gcc-s390x-linux-gnu libc6-dev-s390x-cross gcc-riscv64-linux-gnu libc6-dev-riscv64-cross
          gcc-powerpc64le-linux-gnu libc6-dev-ppc64el-cross llvm gcc-arm-none-eabi)
# The pinned qemu-user (see above): version and the SHA-256 of its .deb.
QEMU_USER_VERSION='1:10.0.2+ds-2+deb13u1~bpo12+1'
QEMU_USER_SHA256=10a2dec99f2b2d0b1097ff0375aea35b89322d6631fc96700511b02e05bf6fef
QEMU_USER_BINS=(qemu-aarch64 qemu-s390x qemu-riscv64 qemu-ppc64le)
QEMU_SYSTEM_PKGS=(qemu-system-arm qemu-system-misc)

step() { echo "install-tools: $*"; }
quiet() { # run a command, show its output only if it fails
    local log; log="$(mktemp)"
    if ! "$@" >"$log" 2>&1; then cat "$log" >&2; rm -f "$log"; echo "install-tools: FAILED: $*" >&2; exit 1; fi
    rm -f "$log"
}

if [[ ${1:-} == -h || ${1:-} == --help ]]; then sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit 0; fi
[[ $(id -u) == 0 ]] || { echo "install-tools: run as root (apt-get)" >&2; exit 1; }
export DEBIAN_FRONTEND=noninteractive

# --- rustup ------------------------------------------------------------------------------------
installed="$(rustup target list --installed)"
missing=()
for t in "${TARGETS[@]}"; do grep -qx "$t" <<<"$installed" || missing+=("$t"); done
if ((${#missing[@]})); then step "rustup target add ${missing[*]}"; quiet rustup target add "${missing[@]}"
else step "rustup targets present"; fi
if ! rustup component list --installed | grep -q '^llvm-tools'; then
    step "rustup component add llvm-tools"; quiet rustup component add llvm-tools
else step "rustup llvm-tools present"; fi

# --- apt: qemu-user, aarch64 cross gcc ----------------------------------------------------------
apt_updated=0
apt_update() { if ((apt_updated == 0)); then step "apt-get update"; quiet apt-get update; apt_updated=1; fi; }
need=()
command -v node >/dev/null || APT_PKGS+=(nodejs)
command -v python3 >/dev/null || APT_PKGS+=(python3)
for p in "${APT_PKGS[@]}"; do dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'ok installed' || need+=("$p"); done
if ((${#need[@]})); then
    apt_update
    step "apt-get install ${need[*]}"
    quiet apt-get install -y --no-install-recommends "${need[@]}"
else step "apt packages present (${APT_PKGS[*]})"; fi

# --- qemu-system-arm / -riscv32 unpacked into .tools/qemu ----------------------------------------
QEMU="$TOOLS/qemu"
qemu_ok() {
    "$ROOT/scripts/qemu-system-arm" --version >/dev/null 2>&1 &&
    "$ROOT/scripts/qemu-system-riscv32" --version >/dev/null 2>&1
}
if ! qemu_ok; then
    apt_update
    mkdir -p "$TOOLS/debs"
    # dpkg's status without qemu-utils, so the resolver plans the install as if it were absent.
    status="$TOOLS/dpkg-status-without-qemu-utils"
    awk 'BEGIN{RS="";ORS="\n\n"} !/^Package: qemu-utils\n/' /var/lib/dpkg/status >"$status"
    mapfile -t debs < <(apt-get install -s --no-install-recommends -o Dir::State::status="$status" \
                            "${QEMU_SYSTEM_PKGS[@]}" | awk '$1=="Inst"{print $2}')
    ((${#debs[@]})) || { echo "install-tools: apt planned no packages for ${QEMU_SYSTEM_PKGS[*]}" >&2; exit 1; }
    step "apt-get download ${#debs[@]} packages into .tools/debs (${QEMU_SYSTEM_PKGS[*]} and their libraries)"
    (cd "$TOOLS/debs" && quiet apt-get download "${debs[@]}")
    step "dpkg -x into .tools/qemu"
    rm -rf "$QEMU"; mkdir -p "$QEMU"
    for d in "$TOOLS"/debs/*.deb; do quiet dpkg -x "$d" "$QEMU"; done
    qemu_ok || { "$ROOT/scripts/qemu-system-arm" --version; "$ROOT/scripts/qemu-system-riscv32" --version; exit 1; }
else step "qemu-system-arm/riscv32 present in .tools/qemu"; fi

# --- qemu-user 10.0.2 unpacked into .tools/qemu-user ----------------------------------------------
QU="$TOOLS/qemu-user"
qemu_user_ok() {
    local b
    for b in "${QEMU_USER_BINS[@]}"; do
        "$QU/usr/bin/$b" --version 2>/dev/null | grep -q 'version 10\.0\.2' || return 1
    done
}
if ! qemu_user_ok; then
    # bookworm-backports for this one download only: a list of its own (debian.sources is not
    # touched), removed again, and apt's lists refreshed without it.
    list=/etc/apt/sources.list.d/smolpbd-backports.list
    echo "deb http://deb.debian.org/debian bookworm-backports main" >"$list"
    step "apt-get download qemu-user $QEMU_USER_VERSION (bookworm-backports)"
    quiet apt-get update
    mkdir -p "$TOOLS/debs-qemu-user"
    rm -f "$TOOLS"/debs-qemu-user/*.deb
    dl_rc=0
    (cd "$TOOLS/debs-qemu-user" && quiet apt-get download "qemu-user=$QEMU_USER_VERSION") || dl_rc=$?
    rm -f "$list"
    quiet apt-get update
    ((dl_rc == 0)) || exit "$dl_rc"
    deb=$(ls "$TOOLS"/debs-qemu-user/qemu-user_*.deb)
    echo "$QEMU_USER_SHA256  $deb" | sha256sum -c --quiet - ||
        { echo "install-tools: $deb: SHA-256 differs from the pinned one" >&2; exit 1; }
    rm -rf "$QU"; mkdir -p "$QU"
    quiet dpkg -x "$deb" "$QU"
    qemu_user_ok || { "$QU/usr/bin/qemu-s390x" --version; exit 1; }
else step "qemu-user 10.0.2 present in .tools/qemu-user"; fi

# --- check that everything starts -----------------------------------------------------------------
check() { local what="$1"; shift; "$@" >/dev/null 2>&1 || { echo "install-tools: $what does not start: $*" >&2; "$@"; exit 1; }; }
for g in aarch64 i686 s390x riscv64 powerpc64le; do check "$g-linux-gnu-gcc" "$g-linux-gnu-gcc" --version; done
"$ROOT/scripts/qemu-system-arm" -machine help | grep -q '^mps2-an386 ' || { echo "install-tools: qemu-system-arm lacks mps2-an386" >&2; exit 1; }
"$ROOT/scripts/qemu-system-arm" -machine help | grep -q '^mps2-an385 ' || { echo "install-tools: qemu-system-arm lacks mps2-an385" >&2; exit 1; }
"$ROOT/scripts/qemu-system-riscv32" -machine help | grep -q '^virt ' || { echo "install-tools: qemu-system-riscv32 lacks virt" >&2; exit 1; }
check node node --version
check python3 python3 --version
step "ok: $("$ROOT/scripts/qemu-system-arm" --version | head -1); $("$QU/usr/bin/qemu-aarch64" --version | head -1)"
