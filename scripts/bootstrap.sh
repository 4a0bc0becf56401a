#!/usr/bin/env bash
# Sourced by scripts/demo and scripts/test: makes .venv with the project installed, installing what a
# fresh Debian machine lacks when run as root: python3-venv, and for the OpenGL back ends (headless,
# viewer, editor) OSMesa, EGL and Mesa's llvmpipe driver, Xvfb and xdotool (window tests) and the X libraries that the
# glfw wheel's bundled libglfw and Blender's bpy (the glTF/OBJ import tests) load. Idempotent and quick
# when nothing changed.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
PY="${PYTHON:-python3}"

need_apt=()
"$PY" -c 'import venv, ensurepip' 2>/dev/null || need_apt+=(python3-venv)
if command -v dpkg-query >/dev/null; then
  for pkg in libosmesa6 libegl1 libegl-mesa0 libgl1 libglx-mesa0 libgl1-mesa-dri xvfb xauth \
             libx11-6 libxrandr2 libxinerama1 libxcursor1 libxi6 xdotool libxkbcommon0 libxxf86vm1 libxfixes3 libxrender1 libsm6; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "ok installed" || need_apt+=("$pkg")
  done
fi
if [ ${#need_apt[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "bootstrap: installing ${need_apt[*]} (apt)" >&2
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need_apt[@]}" >/dev/null
  elif [[ " ${need_apt[*]} " == *" python3-venv "* ]]; then
    echo "bootstrap: please install ${need_apt[*]} (e.g. sudo apt-get install ${need_apt[*]})" >&2
    exit 1
  else
    echo "bootstrap: warning: the OpenGL back ends need ${need_apt[*]} (sudo apt-get install ${need_apt[*]})" >&2
  fi
fi

"$PY" -c 'import sys; assert sys.version_info >= (3, 11), sys.version' || {
  echo "bootstrap: facs-engine needs Python 3.11 or newer" >&2; exit 1; }

if [ ! -x .venv/bin/python ]; then
  echo "bootstrap: creating .venv" >&2
  "$PY" -m venv .venv
fi
stamp=.venv/.facs-engine-installed
want="$(cat pyproject.toml | sha256sum | cut -d' ' -f1)"
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
  echo "bootstrap: installing facs-engine and its dependencies into .venv" >&2
  .venv/bin/python -m pip install -q --upgrade pip >/dev/null 2>&1 || true
  extras=test,render
  # Blender as a module (the glTF import test): wheels exist for CPython 3.11 only; FACS_NO_BLENDER=1 skips it.
  if [ -z "${FACS_NO_BLENDER:-}" ] && .venv/bin/python -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))'; then
    extras=$extras,blender
  fi
  .venv/bin/python -m pip install -q -e ".[$extras]"
  echo "$want" > "$stamp"
fi

# The Khronos glTF-Validator (npm gltf-validator) for the glTF tests, in the project-local .tools/.
if ! command -v npm >/dev/null && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
  echo "bootstrap: installing nodejs npm (apt)" >&2
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq nodejs npm >/dev/null || true
fi
if command -v npm >/dev/null && [ ! -f .tools/node_modules/gltf-validator/package.json ]; then
  echo "bootstrap: installing gltf-validator into .tools/" >&2
  mkdir -p .tools && npm install --silent --no-audit --no-fund --prefix .tools gltf-validator@2.0.0-dev.3.10 >/dev/null \
    || echo "bootstrap: warning: npm could not install gltf-validator; the glTF validator tests will skip" >&2
fi
