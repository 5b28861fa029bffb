#!/usr/bin/env bash
# Run on the GPU machine (CUDA PyTorch, CMake, a compiler; no ROS, no MuJoCo, no network), from
# the repository root, with .device/debs/ from scripts/device/fetch_debs.sh carried along:
#   scripts/device/gpu_run.sh OUT_DIR
# 1. unpacks the Debian 12 .debs into a prefix (dpkg-deb -x, or ar + tar without dpkg);
# 2. builds prospec_train and the core gtests ROS-free against the machine's PyTorch libtorch;
# 3. runs the core gtests;
# 4. trains pixel walker_walk (config/walker_walk.yaml: Table 14; system.device=cuda,
#    render.backend=egl) for the time left;
# 5. writes OUT_DIR/summary.md: env steps/s, updates/s at batch 512, projected time to 100k env
#    steps, GPU memory (nvidia-smi), next to train.csv, eval.csv, curve.svg and the logs.
# Everything, build included, fits in PROSPEC_GPU_BUDGET_S seconds (default 540 = 9 minutes).
# For a CPU rehearsal: PROSPEC_GPU_DEVICE=cpu, a small budget and PROSPEC_GPU_SETS="sac.batch_size=8
# ..." (extra --set overrides, space-separated). Other settings: PROSPEC_GPU_PREFIX (default
# /tmp/prospec-prefix), PROSPEC_GPU_BUILD (default /tmp/prospec-gpu-build), PROSPEC_TORCH_DIR (a
# TorchConfig.cmake directory; default: python3's torch, else the system's),
# PROSPEC_GPU_TEST_FILTER (a gtest filter for prospec_core_test, default all).
set -euo pipefail
start=$(date +%s)
out="${1:?usage: scripts/device/gpu_run.sh OUT_DIR}"
root="$(cd "$(dirname "$0")/../.." && pwd)"
budget="${PROSPEC_GPU_BUDGET_S:-540}"
prefix="${PROSPEC_GPU_PREFIX:-/tmp/prospec-prefix}"
build="${PROSPEC_GPU_BUILD:-/tmp/prospec-gpu-build}"
run_dir="${build}/run_walker_walk_pixels"  # checkpoints stay out of OUT_DIR (they are large)
mkdir -p "$out"
out="$(cd "$out" && pwd)"
log="$out/gpu_run.log"
: >"$log"
say() { echo "gpu_run [$(($(date +%s) - start)) s]: $*" | tee -a "$log"; }
fail() { say "FAILED: $*"; exit 1; }
elapsed() { echo $(($(date +%s) - start)); }

# ---- the machine ----
glibc="$(ldd --version 2>/dev/null | head -1 | grep -oE '[0-9]+\.[0-9]+$' || true)"
say "glibc ${glibc:-unknown}, $(nproc) cores, $(uname -m)"
if [ -n "$glibc" ] && [ "$(printf '%s\n2.36\n' "$glibc" | sort -V | head -1)" != 2.36 ]; then
  fail "Debian 12's libraries need glibc 2.36 or newer, this machine has $glibc"
fi
device="${PROSPEC_GPU_DEVICE:-}"
if [ -z "$device" ]; then
  if command -v nvidia-smi >/dev/null && nvidia-smi -L >/dev/null 2>&1; then device=cuda; else device=cpu; fi
fi
if command -v nvidia-smi >/dev/null; then nvidia-smi -L 2>&1 | tee -a "$log" || true; fi
say "device $device, budget $budget s"

# ---- 1. the .debs into a prefix ----
debs=("$root"/.device/debs/*.deb)
[ -e "${debs[0]}" ] || fail "no .debs in $root/.device/debs: run scripts/device/fetch_debs.sh first"
extract() {  # extract DEB DIR
  if command -v dpkg-deb >/dev/null; then
    dpkg-deb -x "$1" "$2"
  else
    local tmp
    tmp="$(mktemp -d)"
    (cd "$tmp" && ar x "$1" && tar -xf data.tar.* -C "$2")
    rm -rf "$tmp"
  fi
}
rm -rf "$prefix" && mkdir -p "$prefix/glvnd"
for deb in "${debs[@]}"; do
  case "$(basename "$deb")" in
    # glvnd's runtime loaders apart: used only where the machine has none (its driver's first).
    libegl1_* | libgl1_* | libglx0_* | libglvnd0_* | libopengl0_*) extract "$deb" "$prefix/glvnd" ;;
    *) extract "$deb" "$prefix" ;;
  esac
done
lib="$prefix/usr/lib/x86_64-linux-gnu"
glvnd_lib="$prefix/glvnd/usr/lib/x86_64-linux-gnu"
# libgl-dev's libGL.so points at libGL.so.1, which is in the glvnd part (FindOpenGL, that
# MuJoCo's CMake config asks for, wants it to exist; nothing links it).
for so in libGL libOpenGL libGLX libEGL; do
  if [ -e "$glvnd_lib/$so.so.1" ] || [ -e "$glvnd_lib/$so.so.0" ]; then
    ln -sf "$(ls "$glvnd_lib/$so.so."[01] | head -1)" "$lib/$so.so"
  fi
done
# MuJoCo's target names /usr/include/libqhull_r/ absolutely; point it into the prefix.
sed -i 's|/usr/include/libqhull_r/|${_IMPORT_PREFIX}/include/libqhull_r/|' \
  "$lib/cmake/mujoco/mujocoTargets.cmake"
export LD_LIBRARY_PATH="$lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
# (grep without -q: an early exit would make ldconfig's SIGPIPE fail the pipeline.)
if ! /sbin/ldconfig -p 2>/dev/null | grep 'libEGL.so.1 ' >/dev/null; then
  say "no libEGL.so.1 on this machine: using Debian's glvnd loader from the prefix"
  export LD_LIBRARY_PATH="$LD_LIBRARY_PATH:$glvnd_lib"
fi
say "unpacked ${#debs[@]} .debs into $prefix ($(du -sh "$prefix" | cut -f1))"

# ---- 2. build, ROS-free, against this machine's libtorch ----
torch_dir="${PROSPEC_TORCH_DIR:-}"
if [ -z "$torch_dir" ] && command -v python3 >/dev/null; then
  torch_prefix="$(python3 -c 'import torch; print(torch.utils.cmake_prefix_path)' 2>/dev/null || true)"
  if [ -n "$torch_prefix" ]; then
    torch_dir="$torch_prefix/Torch"
    say "PyTorch $(python3 -c 'import torch; print(torch.__version__, "cuda", torch.version.cuda)')"
  fi
fi
cmake_args=(-DCMAKE_BUILD_TYPE=Release -DPROSPEC_WITH_ROS=OFF "-DCMAKE_PREFIX_PATH=$prefix/usr")
[ -n "$torch_dir" ] && cmake_args+=("-DTorch_DIR=$torch_dir")
command -v ninja >/dev/null && [ ! -f "$build/Makefile" ] && cmake_args+=(-G Ninja)
[ -n "${CMAKE_CXX_COMPILER_LAUNCHER:-}" ] && cmake_args+=("-DCMAKE_CXX_COMPILER_LAUNCHER=$CMAKE_CXX_COMPILER_LAUNCHER")
cmake -S "$root" -B "$build" "${cmake_args[@]}" >"$out/cmake.log" 2>&1 ||
  { tail -30 "$out/cmake.log"; fail "cmake configure (see cmake.log)"; }
grep -E '^-- prospec:' "$out/cmake.log" | tee -a "$log"
build_start=$(date +%s)
targets=(prospec_train prospec_core_test prospec_core_cuda_test)
cmake --build "$build" -j"$(nproc)" --target "${targets[@]}" >"$out/build.log" 2>&1 ||
  { tail -30 "$out/build.log"; fail "build (see build.log)"; }
say "built ${targets[*]} in $(($(date +%s) - build_start)) s"
grep -i 'warning:' "$out/build.log" | head -5 | tee -a "$log" || true

# ---- 3. the core gtests (CPU tensors: they choose no device) and the CUDA one ----
test_limit=$(((budget - $(elapsed)) / 4))
[ "$test_limit" -gt 240 ] && test_limit=240
test_start=$(date +%s)
if timeout "$test_limit" "$build/prospec_core_test" --gtest_brief=1 \
  --gtest_filter="${PROSPEC_GPU_TEST_FILTER:-*}" \
  --gtest_output="xml:$out/prospec_core_test.xml" >"$out/core_test.log" 2>&1; then
  say "prospec_core_test passed in $(($(date +%s) - test_start)) s"
else
  say "prospec_core_test FAILED or ran past $test_limit s (core_test.log); training anyway"
fi
# The pixel update on the GPU (skips itself without CUDA).
if timeout 120 "$build/prospec_core_cuda_test" >"$out/cuda_test.log" 2>&1; then
  say "prospec_core_cuda_test: $(grep -Eo '(PASSED|SKIPPED).*' "$out/cuda_test.log" | head -1)"
else
  say "prospec_core_cuda_test FAILED (cuda_test.log); training anyway"
fi

# ---- 4. train for the time left ----
left=$((budget - $(elapsed) - 25))  # 25 s for the checkpoint on SIGINT and the summary
[ "$left" -ge 20 ] || fail "only $left s left for training"
sets=(system.device="$device" render.backend=egl)
# shellcheck disable=SC2206
sets+=(${PROSPEC_GPU_SETS:-} train.checkpoint_replay=false)
set_args=()
for s in "${sets[@]}"; do set_args+=(--set "$s"); done
smi_pid=""
if [ "$device" = cuda ]; then
  nvidia-smi --query-gpu=timestamp,memory.used,memory.total,utilization.gpu --format=csv,nounits \
    -l 2 >"$out/nvidia_smi.csv" 2>/dev/null &
  smi_pid=$!
fi
rm -rf "$run_dir"
say "training walker_walk from pixels for $left s: ${sets[*]}"
set +e
timeout -s INT -k 20 "$left" "$build/prospec_train" --config "$root/config/walker_walk.yaml" \
  --obs pixels --seed 1 --out "$run_dir" "${set_args[@]}" >"$out/train.log" 2>&1
rc=$?
set -e
[ -n "$smi_pid" ] && kill "$smi_pid" 2>/dev/null
# 124/130: stopped by the time limit (SIGINT: the trainer saves and exits).
case "$rc" in 0 | 124 | 130) say "training stopped (exit $rc)" ;; *)
  tail -20 "$out/train.log"; fail "prospec_train exit $rc (train.log)" ;; esac
for f in train.csv eval.csv config.yaml; do [ -f "$run_dir/$f" ] && cp "$run_dir/$f" "$out/"; done
grep -m1 'prospec: rendering with' "$out/train.log" | tee -a "$log" || true

# ---- 5. summary and curve ----
python3 "$root/scripts/device/summarize_run.py" --out "$out" --device "$device" \
  --seconds "$left" | tee -a "$log"
say "done in $(elapsed) s"
