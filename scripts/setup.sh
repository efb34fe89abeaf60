# Sourced by scripts/run and scripts/test: installs what the lab needs on a
# fresh Debian or Ubuntu machine, once, and activates its virtualenv.
#   $1: "run" or "test" (the test suite also needs Xvfb and the test extras)
set -euo pipefail
purpose=${1:-run}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

# System packages: Mesa's EGL and llvmpipe (headless OpenGL), GLX for the window,
# Python's venv; Khronos' GLSL front end, which the grader reads submissions with;
# Xvfb for the GUI tests on a machine without a display.
packages=(libegl1 libegl-mesa0 libgl1-mesa-dri libgl1 libglx-mesa0 python3-venv glslang-tools)
# The tests also compile the code view's C against the GL headers.
# The GUI tests read the window back (ImageMagick's import) and drive a real pointer (xdotool);
# the fixed-function harness calls Mesa's GLU, and the code view's C includes GLUT's header;
# the lecture export's test reads the PDF back with poppler's pdfinfo, pdftoppm and pdfimages.
if [ "$purpose" = test ]; then
  packages+=(xvfb xauth gcc libc6-dev libgl-dev libopengl-dev imagemagick xdotool libglu1-mesa libglu1-mesa-dev libglut-dev poppler-utils)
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

# The virtualenv, holding exactly the versions in the lock (requirements/run.txt, or
# requirements/test.txt for the tests), re-synced only when the lock or pyproject.toml
# changes. The lab itself is installed without resolving anything (--no-deps), so a
# release elsewhere can never change what these commands install.
venv="$root/.venv"
lock="requirements/$purpose.txt"
stamp="$venv/.installed-$(cat "$lock" pyproject.toml | sha1sum | cut -c1-12)-$purpose"
if [ ! -f "$stamp" ]; then
  [ -x "$venv/bin/python" ] || "$python" -m venv "$venv"
  echo "lightlab: installing the locked Python packages into .venv ($lock)" >&2
  log="$venv/install.log"
  pip=("$venv/bin/python" -m pip install --disable-pip-version-check --no-input)
  # The lab's build backend comes from the lock too, hence --no-build-isolation.
  if ! { "${pip[@]}" -r "$lock" && "${pip[@]}" --no-deps --no-build-isolation -e .; } >"$log" 2>&1; then
    grep -v -i "^warning: location" "$log" | tail -20 >&2
    echo "lightlab: installing $lock into .venv failed (the whole log: $log)" >&2
    exit 1
  fi
  "$venv/bin/python" -c "import app, moderngl" || { echo "lightlab: install failed" >&2; exit 1; }
  rm -f "$venv"/.installed-*
  touch "$stamp"
fi
export PATH="$venv/bin:$PATH"
