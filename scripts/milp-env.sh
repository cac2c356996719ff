# Source this file (`. scripts/milp-env.sh`) before building with `--features milp`.
#
# The MILP baseline uses HiGHS, whose bundled C++ builds with cmake and whose
# Rust bindings are generated with libclang. A fresh machine with only the
# Rust toolchain has neither, so when they are missing this installs both
# from PyPI into target/toolenv (a Python venv: no root, no system packages)
# and puts them on PATH / LIBCLANG_PATH for this shell.
_rmures_root="$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")/.." && pwd)"
_rmures_need=0
command -v cmake >/dev/null 2>&1 || _rmures_need=1
if [ -z "${LIBCLANG_PATH:-}" ] && ! ldconfig -p 2>/dev/null | grep -Eq 'libclang(-[0-9.]+)?\.so(\.[0-9]+)? '; then
  _rmures_need=1
fi
if [ "$_rmures_need" = 1 ]; then
  _rmures_venv="$_rmures_root/target/toolenv"
  if [ ! -x "$_rmures_venv/bin/cmake" ] || ! "$_rmures_venv/bin/python" -c 'import clang' 2>/dev/null; then
    echo "scripts/milp-env.sh: installing cmake and libclang from PyPI into target/toolenv" >&2
    python3 -m venv "$_rmures_venv"
    "$_rmures_venv/bin/pip" install --quiet --disable-pip-version-check cmake libclang
  fi
  export PATH="$_rmures_venv/bin:$PATH"
  LIBCLANG_PATH="$("$_rmures_venv/bin/python" -c 'import clang, os; print(os.path.join(os.path.dirname(clang.__file__), "native"))')"
  export LIBCLANG_PATH
fi
unset _rmures_root _rmures_need _rmures_venv
