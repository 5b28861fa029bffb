# Sourced by the other scripts: the environment prospec builds and runs in.
# Debian's python3 must come first: a pyenv python3 on PATH lacks ROS's modules (catkin fails).
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:$PATH"
export PYTHONNOUSERSITE=1
export ROS_HOSTNAME="${ROS_HOSTNAME:-localhost}"
export ROS_MASTER_URI="${ROS_MASTER_URI:-http://localhost:11311}"
export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"
# OpenBLAS picks its kernels from the CPU model. A CPU it does not know (these VMs report a
# generic "Intel(R) Xeon(R) Processor") gets its Prescott (SSE3) kernels: GEMM 22 GFLOP/s on one
# core here, 82 with SkylakeX's (docs/studies/learning_core.md). Choose by the instruction sets the CPU
# reports, unless the user set OPENBLAS_CORETYPE.
if [ -z "${OPENBLAS_CORETYPE:-}" ] && [ -r /proc/cpuinfo ]; then
  case " $(grep -m1 '^flags' /proc/cpuinfo) " in
    *" avx512f "*) export OPENBLAS_CORETYPE=SkylakeX ;;
    *" avx2 "*) export OPENBLAS_CORETYPE=Haswell ;;
  esac
fi
PROSPEC_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PROSPEC_ROOT
prospec_source_install() {
  if [ -f "$PROSPEC_ROOT/install/setup.sh" ]; then
    # shellcheck disable=SC1091
    set +u; . "$PROSPEC_ROOT/install/setup.sh"; set -u
    export PYTHONPATH="$PROSPEC_ROOT/install/prospec/lib/python3/dist-packages:${PYTHONPATH:-}"
  fi
}
