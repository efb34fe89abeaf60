# Sourced by scripts/run and scripts/test: installs what the lab needs on a
# fresh Debian or Ubuntu machine, once, and activates its virtualenv.
#   $1: "run" or "test" (the test suite also needs Xvfb and the test extras)
set -euo pipefail
purpose=${1:-run}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

# System packages: Mesa's EGL and llvmpipe (headless OpenGL), GLX for the window,
# Python's venv; Xvfb for the GUI tests on a machine without a display.
packages=(libegl1 libegl-mesa0 libgl1-mesa-dri libgl1 libglx-mesa0 python3-venv)
# The tests also compile the code view's C against the GL headers.
# The GUI tests read the window back (ImageMagick's import) and drive a real pointer (xdotool);
# the fixed-function harness calls Mesa's GLU, and the code view's C includes GLUT's header.
if [ "$purpose" = test ]; then
  packages+=(xvfb xauth gcc libc6-dev libgl-dev libopengl-dev imagemagick xdotool libglu1-mesa libglu1-mesa-dev libglut-dev)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing+=("$p")
done
# python3-venv only matters where the system python lacks venv (pyenv and others have it).
if python3 -c "import venv, ensurepip" 2>/dev/null; then
  missing=("${missing[@]/python3-venv}")
fi
read -r -a missing <<<"${missing[*]:-}"
if [ "${#missing[@]}" -gt 0 ]; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "lightlab: installing system packages: ${missing[*]}" >&2
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq >/dev/null
    apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  else
    echo "lightlab: missing system packages: ${missing[*]}" >&2
    echo "  install them with: sudo apt-get install ${missing[*]}" >&2
    exit 1
  fi
fi

python=${PYTHON:-python3}
if ! "$python" -c 'import sys; sys.exit(sys.version_info < (3, 11))' 2>/dev/null; then
  echo "lightlab: Python 3.11 or newer is needed (found: $("$python" --version 2>&1))" >&2
  exit 1
fi

# The virtualenv, re-synced only when pyproject.toml changes.
venv="$root/.venv"
extras=$([ "$purpose" = test ] && echo "[test]" || echo "")
stamp="$venv/.installed-$(sha1sum pyproject.toml | cut -c1-12)$purpose"
if [ ! -f "$stamp" ]; then
  [ -x "$venv/bin/python" ] || "$python" -m venv "$venv"
  echo "lightlab: installing Python packages into .venv ($purpose)" >&2
  "$venv/bin/python" -m pip install -q --disable-pip-version-check --upgrade pip >/dev/null 2>&1 || true
  "$venv/bin/python" -m pip install -q --disable-pip-version-check -e ".$extras" 2>&1 \
    | grep -v -i "^warning: location" >&2 || true
  "$venv/bin/python" -c "import app, moderngl" || { echo "lightlab: install failed" >&2; exit 1; }
  touch "$stamp"
fi
export PATH="$venv/bin:$PATH"
