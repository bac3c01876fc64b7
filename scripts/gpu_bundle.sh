#!/usr/bin/env bash
# Packs what scripts/gpu_check.sh needs on a GPU machine that has a driver but none of the testbed's Debian
# packages (a CUDA image; nothing can be installed there), as one .tar.xz:
#   bin/       vfsd, vfsd_bench, vfsd_datasets and vfsd_gpu_test from an EGL-only Release build
#              (VFSD_GL_OSMESA=OFF: no Mesa, so no LLVM; OpenVDB left out: the GPU checks need neither)
#   lib/       every shared library they load, Debian's glibc and dynamic loader among them, and glvnd's
#              libEGL (the machine's driver supplies the EGL vendor library, found at run time)
#   datasets/  the Table 1 scenarios and their meshes (scripts/datasets.sh makes them first if missing)
# The binaries' interpreter is /tmp/vfsd_gpu_bundle/lib/ld-linux-x86-64.so.2 and their RPATH $ORIGIN/../lib
# (patchelf), so they run whatever the machine's own glibc is; gpu_check.sh unpacks the bundle there.
#
#   scripts/gpu_bundle.sh                  # -> .gpu_bundle/vfsd_gpu_bundle.tar.xz (ignored by git)
#   scripts/gpu_bundle.sh --check          # then (as root) deform a scenario in a chroot that holds only
#                                          # the unpacked bundle, /proc and /dev: nothing from this system
#   scripts/gpu_check.sh --bundle .gpu_bundle/vfsd_gpu_bundle.tar.xz   # on the GPU machine
# Env: BUILD_DIR (default build-gpu-bundle), JOBS, BUNDLE_OUT (the archive's path).
set -euo pipefail
check=0
case "${1:-}" in
  "") ;;
  --check) check=1 ;;
  *) echo "gpu_bundle: unknown argument '$1' (only --check)" >&2; exit 2 ;;
esac
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
build="${BUILD_DIR:-$root/build-gpu-bundle}"
archive="${BUNDLE_OUT:-$root/.gpu_bundle/vfsd_gpu_bundle.tar.xz}"
prefix=/tmp/vfsd_gpu_bundle  # where gpu_check.sh unpacks it: the binaries' interpreter lives there
table1=(table1_dragon table1_leg1 table1_leg2 table1_finger)

"$root/scripts/setup.sh" patchelf xz-utils
if [ ! -f "$build/CMakeCache.txt" ]; then
  mkdir -p "$build"
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DVFSD_WITH_GL=ON -DVFSD_GL_OSMESA=OFF \
        -DCMAKE_DISABLE_FIND_PACKAGE_OpenVDB=ON -DVFSD_BUILD_TESTS=ON -DVFSD_BUILD_BENCH=ON -DVFSD_INSTALL=OFF \
        > "$build/configure.log" 2>&1 \
    || { cat "$build/configure.log" >&2; echo "gpu_bundle: configure failed (log: $build/configure.log)" >&2; exit 1; }
fi
grep -q 'VFSD_GL_OSMESA:BOOL=OFF' "$build/CMakeCache.txt" \
  || { echo "gpu_bundle: $build was configured with OSMesa (it would pull in Mesa's LLVM); use another BUILD_DIR" >&2; exit 1; }
cmake --build "$build" -j "${JOBS:-$(nproc)}" --target vfsd vfsd_bench vfsd_datasets_tool vfsd_gpu_test \
  > "$build/bundle-build.log" 2>&1 || { tail -40 "$build/bundle-build.log" >&2; exit 1; }

missing=()
for n in "${table1[@]}"; do [ -f "$root/datasets/scenarios/$n.json" ] || missing+=("$n"); done
if [ ${#missing[@]} -gt 0 ]; then
  echo "gpu_bundle: generating ${missing[*]} (scripts/datasets.sh)"
  DATASETS_SPECS="${table1[*]}" DATASETS_SKIP_SCALING=1 DATASETS_SKIP_DEFORM=1 "$root/scripts/datasets.sh"
fi

stage="$(mktemp -d)"
trap 'rm -rf "$stage"' EXIT
b="$stage/vfsd_gpu_bundle"
mkdir -p "$b/bin" "$b/lib" "$b/datasets/scenarios" "$b/datasets/meshes/refined"
for exe in bin/vfsd bin/vfsd_bench bin/vfsd_datasets tests/vfsd_gpu_test; do cp "$build/$exe" "$b/bin/"; done

# The library closure as this machine's loader resolves it; glibc's compatibility stubs too, because the
# driver's libraries may ask for them and must not get the other machine's glibc.
ldd_out="$(for exe in "$b"/bin/*; do ldd "$exe"; done)"
if grep -q 'not found' <<< "$ldd_out"; then
  echo "gpu_bundle: libraries not found: $(grep 'not found' <<< "$ldd_out" | awk '{print $1}' | sort -u | tr '\n' ' ')" >&2
  exit 1
fi
libs="$(awk '$2 == "=>" && $3 ~ /^\// {print $3} $1 ~ /^\// {print $1}' <<< "$ldd_out" | sort -u)"
multiarch="$(dirname "$(ldd "$b/bin/vfsd" | awk '$1 == "libc.so.6" {print $3}')")"
for stub in libdl.so.2 libpthread.so.0 librt.so.1 libutil.so.1 libresolv.so.2; do
  [ -e "$multiarch/$stub" ] && libs+=$'\n'"$multiarch/$stub"
done
while read -r lib; do
  [ -n "$lib" ] && cp -L "$lib" "$b/lib/$(basename "$lib")"
done <<< "$libs"
[ -f "$b/lib/ld-linux-x86-64.so.2" ] || { echo "gpu_bundle: no ld-linux-x86-64.so.2 among the libraries" >&2; exit 1; }
if ls "$b/lib" | grep -q -E '^lib(OSMesa|LLVM|openvdb)'; then
  echo "gpu_bundle: the build links OSMesa, LLVM or OpenVDB; the bundle would not fit the transfer limit" >&2
  exit 1
fi
for exe in "$b"/bin/*; do
  patchelf --set-interpreter "$prefix/lib/ld-linux-x86-64.so.2" --force-rpath --set-rpath '$ORIGIN/../lib' "$exe"
done

for n in "${table1[@]}"; do
  scenario="$root/datasets/scenarios/$n.json"
  cp "$scenario" "$b/datasets/scenarios/"
  mesh="$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["mesh"])' "$scenario")"
  case "$mesh" in
    ../meshes/*) mkdir -p "$b/datasets/meshes/$(dirname "${mesh#../meshes/}")"
                 cp "$root/datasets/scenarios/$mesh" "$b/datasets/meshes/${mesh#../meshes/}" ;;
    builtin:*) ;;
    *) echo "gpu_bundle: $scenario: mesh '$mesh' is not under datasets/meshes" >&2; exit 1 ;;
  esac
done
{
  echo "built: $(date -u +%FT%TZ) on $(uname -n)"
  echo "git: $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)$(git -C "$root" diff --quiet 2>/dev/null || echo ' (with uncommitted changes)')"
  echo "glibc: $(ldd --version | head -1)"
} > "$b/BUNDLE.txt"

mkdir -p "$(dirname "$archive")"
tar -C "$stage" -cJf "$archive.tmp" vfsd_gpu_bundle
mv "$archive.tmp" "$archive"
echo "gpu_bundle: $archive ($(du -h "$archive" | cut -f1); $(ls "$b/lib" | wc -l) libraries)"

if [ "$check" = 1 ]; then
  [ "$(id -u)" -eq 0 ] || { echo "gpu_bundle: --check needs root (chroot)" >&2; exit 1; }
  jail="$stage/jail"
  mkdir -p "$jail/tmp" "$jail/proc" "$jail/dev" "$jail/repo/experiments"
  tar -C "$jail/tmp" -xJf "$archive"
  cp -r "$root/experiments/scenarios" "$jail/repo/experiments/"
  # The staging folder is removed only once neither bind mount is left in it; else it stays (and says so).
  cleanup() {
    umount "$jail/proc" 2>/dev/null || true
    umount "$jail/dev" 2>/dev/null || true
    if mountpoint -q "$jail/proc" || mountpoint -q "$jail/dev"; then
      echo "gpu_bundle: could not unmount the binds in $jail; remove it by hand after unmounting" >&2
    else
      rm -rf --one-file-system "$stage"
    fi
  }
  trap cleanup EXIT
  mount --bind /proc "$jail/proc" && mount --bind /dev "$jail/dev"
  rc=0
  chroot "$jail" "$prefix/bin/vfsd" deform /repo/experiments/scenarios/cylinder_bend90.json --metrics volume \
    --report /tmp/report.json -q || rc=$?
  [ "$rc" = 0 ] && [ -s "$jail/tmp/report.json" ] || { echo "gpu_bundle: --check: vfsd deform in the chroot failed (exit $rc)" >&2; exit 1; }
  chroot "$jail" "$prefix/bin/vfsd_gpu_test" --gtest_list_tests > /dev/null \
    || { echo "gpu_bundle: --check: vfsd_gpu_test does not start in the chroot" >&2; exit 1; }
  # No EGL vendor in the chroot: the GLSL backend must fail with its message (exit 1), not crash.
  rc=0
  chroot "$jail" "$prefix/bin/vfsd" deform /repo/experiments/scenarios/cylinder_bend90.json -m vfsd-glsl -q \
    2> "$stage/glsl.err" || rc=$?
  [ "$rc" = 1 ] && grep -q 'no GL context' "$stage/glsl.err" ||
    { echo "gpu_bundle: --check: vfsd-glsl without a GL vendor exited $rc: $(cat "$stage/glsl.err")" >&2; exit 1; }
  echo "gpu_bundle: --check: vfsd deform ran in a chroot holding only the bundle (report $(wc -c < "$jail/tmp/report.json") bytes); vfsd_gpu_test starts; vfsd-glsl exits 1 ($(head -c 60 "$stage/glsl.err")...)"
fi
