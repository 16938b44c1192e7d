# Copyright 2026 The swarm_route Authors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

# Bootstrap of the swarm_route workspace; sourced by ./swarm-route, not run on its own.
#
# Two modes:
#   system: ROS 2 Jazzy is installed (/opt/ros/jazzy) or sourced (ROS_DISTRO=jazzy). The venv
#           sees the system's site-packages; only the "project" sections of requirements.txt go in.
#   venv:   no ROS on the machine. ROS 2 Jazzy comes from the ros-jazzy-* wheels on PyPI,
#           installed with everything else from requirements.txt into .venv.
# Set SWARM_ROUTE_ROS=venv or SWARM_ROUTE_ROS=system to force a mode, SWARM_ROUTE_PYTHON to pick
# the interpreter that creates .venv (default: python3).
#
# Every step writes its output to log/bootstrap/; the stamp .venv/swarm-route.stamp is written
# only after all steps succeeded. Unchanged inputs make sr_ensure_bootstrapped a no-op.

SR_VENV="$SR_ROOT/.venv"
SR_STAMP="$SR_VENV/swarm-route.stamp"
SR_LOG="$SR_ROOT/log/bootstrap"
SR_SYSTEM_ROS_SETUP=/opt/ros/jazzy/setup.bash

sr_say() { printf 'swarm-route: %s\n' "$*" >&2; }

# Every step, in order; a step says "[k/3]" so a newcomer sees how far along it is.
SR_STEPS=4
# On a terminal the status line is redrawn every second; elsewhere (CI logs) a line is
# printed every SR_PROGRESS_EVERY seconds.
SR_PROGRESS_EVERY="${SR_PROGRESS_EVERY:-20}"

sr_last_line() {
  # The last non-empty line of the logs named, trimmed to fit a status line.
  local file line=''
  for file in "$@"; do
    [[ -f "$file" ]] || continue
    line="$(tail -c 2000 "$file" 2>/dev/null | tr '\r' '\n' | sed -e 's/\x1b\[[0-9;]*m//g' \
      | grep -v '^[[:space:]]*$' | tail -n 1 || true)"
  done
  printf '%s' "${line:0:70}"
}

sr_run_step() {
  # Run "$@" with its output in LOG, showing the step, the time it has taken and the last
  # line of LOG (and of EXTRA, a log the command writes itself) until it ends; return its
  # status. Usage: sr_run_step NUMBER WHAT LOG EXTRA command...
  local number="$1" what="$2" log="$3" extra="$4" pid began=$SECONDS status=0 shown=0
  shift 4
  sr_say "[$number/$SR_STEPS] $what (log: $log)"
  # Its own process group (set -m), so Ctrl-C or a TERM ends the step's every process
  # (colcon's make and compilers too) and never leaves one running.
  set -m
  "$@" >"$log" 2>&1 &
  pid=$!
  set +m
  # shellcheck disable=SC2064  # the pid is meant to be expanded now
  trap "kill -TERM -- -$pid 2>/dev/null || true; wait $pid 2>/dev/null || true; \
    printf '\\n' >&2; exit 130" INT TERM
  local tty=false
  if [[ -t 2 ]]; then tty=true; fi
  while kill -0 "$pid" 2>/dev/null; do
    sleep 1
    local elapsed=$((SECONDS - began)) last
    # shellcheck disable=SC2086  # EXTRA may be a glob of the packages' logs
    last="$(sr_last_line "$log" $extra)"
    if $tty; then
      printf '\r\033[K  %3d s  %s' "$elapsed" "$last" >&2
    elif ((elapsed - shown >= SR_PROGRESS_EVERY)); then
      shown=$elapsed
      printf '  %3d s  %s\n' "$elapsed" "$last" >&2
    fi
  done
  wait "$pid" || status=$?
  trap - INT TERM
  if $tty; then printf '\r\033[K' >&2; fi
  if ((status == 0)); then
    sr_say "[$number/$SR_STEPS] done in $((SECONDS - began)) s"
  fi
  return "$status"
}

sr_fail() {
  # Print what failed and what to do, then stop with a non-zero status.
  printf 'swarm-route: error: %s\n' "$1" >&2
  shift
  local line
  for line in "$@"; do printf '  %s\n' "$line" >&2; done
  exit 1
}

sr_mode() {
  case "${SWARM_ROUTE_ROS:-}" in
    venv|system) echo "$SWARM_ROUTE_ROS"; return ;;
    '') ;;
    *) sr_fail "SWARM_ROUTE_ROS=$SWARM_ROUTE_ROS is neither 'venv' nor 'system'." ;;
  esac
  if [[ "${ROS_DISTRO:-}" == jazzy || -f "$SR_SYSTEM_ROS_SETUP" ]]; then
    echo system
  else
    echo venv
  fi
}

# What the build consumes. Python modules inside the packages are symlinked into install/ by
# colcon --symlink-install, so only their names count (a new module needs no rebuild either, but
# a removed one leaves a dangling link); setup.py, package.xml, CMakeLists.txt, messages and data
# files count by size and mtime. A content hash of requirements.txt and of this script decides
# whether pip runs again.
sr_requirements_hash() {
  cat "$SR_ROOT/requirements.txt" "$SR_ROOT/tools/bootstrap.sh" | sha1sum | cut -d' ' -f1
}

sr_sources_hash() {
  (cd "$SR_ROOT" && find src -type f \
      -not -path '*/__pycache__/*' -not -path '*.egg-info/*' -not -name '*.pyc' \
      -printf '%p %s %T@\n') \
    | awk '$1 ~ /^src\/[^\/]+\/.+\/.+\.py$/ { print $1; next } { print }' \
    | LC_ALL=C sort | sha1sum | cut -d' ' -f1
}

sr_stamp_line() {
  # One line per input; compared line by line so only stale steps run again.
  local mode
  mode="$(sr_mode)"
  printf 'mode %s\nrequirements %s\nsources %s\n' \
    "$mode" "$(sr_requirements_hash)" "$(sr_sources_hash)"
}

sr_stamp_value() {
  # Value of KEY in the existing stamp, empty when there is none (bash only: every command
  # asks it, and a process more costs most on a loaded machine).
  [[ -f "$SR_STAMP" ]] || return 0
  local key value
  while read -r key value; do
    if [[ "$key" == "$1" ]]; then printf '%s\n' "$value"; fi
  done <"$SR_STAMP"
}

sr_check_python() {
  local python="$1" version
  command -v "$python" >/dev/null 2>&1 \
    || sr_fail "'$python' was not found." \
      "Install Python 3.11 to 3.13 (with its headers) or set SWARM_ROUTE_PYTHON to one."
  version="$("$python" -c 'import sys; print("%d.%d" % sys.version_info[:2])')"
  case "$version" in
    3.11|3.12|3.13) ;;
    # ROS 2 Jazzy runs on 3.10 to 3.13, but requirements.txt pins numpy 2.4 and scipy 1.17,
    # which need 3.11 or newer: on 3.10 pip would fail only after minutes of downloads.
    *) sr_fail "$python is Python $version; swarm_route needs Python 3.11 to 3.13 (ROS 2 Jazzy's 3.10 to 3.13, less 3.10: numpy 2.4 and scipy 1.17 need 3.11)." \
         "Install one of those and run: SWARM_ROUTE_PYTHON=python3.12 ./swarm-route bootstrap" ;;
  esac
  "$python" -c 'import venv, ensurepip' 2>/dev/null \
    || sr_fail "$python has no venv/ensurepip module." \
      "On Debian/Ubuntu: apt-get install python3-venv"
}

sr_create_venv() {
  local mode="$1" python="${SWARM_ROUTE_PYTHON:-python3}"
  local want_system=false
  if [[ "$mode" == system ]]; then want_system=true; fi
  if [[ -x "$SR_VENV/bin/python" ]]; then
    # A venv of the other mode, or whose interpreter vanished, is rebuilt from scratch.
    if grep -q "include-system-site-packages = $want_system" "$SR_VENV/pyvenv.cfg" 2>/dev/null \
        && "$SR_VENV/bin/python" -c '' 2>/dev/null; then
      return
    fi
    sr_say "recreating .venv (mode or interpreter changed)"
    rm -rf "$SR_VENV" "$SR_ROOT/build" "$SR_ROOT/install"
  fi
  if [[ "$mode" == system ]]; then
    # The venv must use the interpreter ROS was built for.
    python=/usr/bin/python3
  fi
  sr_check_python "$python"
  # --without-pip: uv installs into the venv from outside; pip is added (ensurepip) only when
  # bootstrap falls back to it. ensurepip's pip and setuptools took 6 to 43 s.
  local flags=(--without-pip)
  if [[ "$mode" == system ]]; then flags+=(--system-site-packages); fi
  sr_run_step 1 "creating .venv with $("$python" --version 2>&1) ($mode mode)" \
      "$SR_LOG/venv.log" '' "$python" -m venv "${flags[@]}" "$SR_VENV" \
    || sr_fail "creating $SR_VENV failed; see $SR_LOG/venv.log"
}

# uv installs requirements.txt (parallel downloads, a Rust installer: about 30 s instead of
# pip's 130 to 290 s, docs/setup.md); it comes from PyPI, pinned, into .venv/swarm-route-uv.
# SWARM_ROUTE_INSTALLER=pip forces pip; pip is also used when uv cannot be had.
SR_UV_VERSION=0.13.8
SR_UV_HOME="$SR_VENV/swarm-route-uv"

sr_find_uv() {
  # Print the uv to use, installing the pinned one when needed; fail when there is none.
  local python="$1"
  if [[ -x "$SR_UV_HOME/bin/uv" ]] && "$SR_UV_HOME/bin/uv" --version >/dev/null 2>&1; then
    echo "$SR_UV_HOME/bin/uv"
    return
  fi
  if command -v uv >/dev/null 2>&1 && uv --version >/dev/null 2>&1; then
    command -v uv
    return
  fi
  echo "uv $SR_UV_VERSION: pip install --target $SR_UV_HOME" >&2
  "$python" -m pip install --disable-pip-version-check --progress-bar off --no-compile \
      --target "$SR_UV_HOME" "uv==$SR_UV_VERSION" >&2 || return 1
  "$SR_UV_HOME/bin/uv" --version >&2 || return 1
  echo "$SR_UV_HOME/bin/uv"
}

sr_install_requirements() {
  # Install REQS into .venv with uv, or with pip when uv cannot be had (step 2's command).
  local reqs="$1" uv base
  base="$(awk -F' = ' '$1 == "executable" { print $2 }' "$SR_VENV/pyvenv.cfg")"
  if [[ "${SWARM_ROUTE_INSTALLER:-uv}" != pip ]] && uv="$(sr_find_uv "${base:-python3}")"; then
    echo "installing with $uv ($("$uv" --version))"
    "$uv" pip install --python "$SR_VENV/bin/python" --no-progress -r "$reqs"
    return
  fi
  echo "installing with pip (SWARM_ROUTE_INSTALLER=${SWARM_ROUTE_INSTALLER:-uv}, or no uv)"
  if ! "$SR_VENV/bin/python" -m pip --version >/dev/null 2>&1; then
    "$SR_VENV/bin/python" -m ensurepip --default-pip
  fi
  # --no-compile: Python compiles a module when it is first imported; compiling all of the
  # 6400 modules of .venv up front took a third of pip's time and ~100 MB (docs/setup.md).
  "$SR_VENV/bin/python" -m pip install --disable-pip-version-check --progress-bar off \
    --no-compile -r "$reqs"
}

sr_pip_install() {
  local mode="$1" reqs="$SR_ROOT/requirements.txt"
  if [[ "$mode" == system ]]; then
    # Only the project sections, and never numpy: the system's ROS is built against its own.
    reqs="$SR_LOG/requirements-system.txt"
    awk '/^# === /{ keep = ($3 == "project:") } keep && !/^numpy==/' \
      "$SR_ROOT/requirements.txt" >"$reqs"
  fi
  if ! sr_run_step 2 "installing Python packages into .venv (uv, else pip)" \
      "$SR_LOG/pip.log" '' sr_install_requirements "$reqs"; then
    grep -E '^(ERROR|error):' "$SR_LOG/pip.log" | head -5 >&2 || true
    sr_fail "installing $reqs failed; full output in $SR_LOG/pip.log" \
      "If a download failed, check the connection to PyPI and run ./swarm-route bootstrap again." \
      "SWARM_ROUTE_INSTALLER=pip ./swarm-route bootstrap uses pip instead of uv."
  fi
}

sr_ros_prefix() {
  # Where the ros-jazzy-* wheels put share/ament_index: the venv root (sys.prefix).
  echo "$SR_VENV"
}

sr_fix_wheel_cmake_paths() {
  # The wheels were built in a manylinux image; their CMake export files name that image's
  # Python (/opt/python/cp3XX-cp3XX/...) for the Python and numpy include folders. Point them at
  # this venv's interpreter. Only files inside .venv are edited.
  local python="$SR_VENV/bin/python" py_include numpy_include site
  py_include="$("$python" -c 'import sysconfig; print(sysconfig.get_paths()["include"])')"
  numpy_include="$("$python" -c 'import numpy; print(numpy.get_include())')"
  site="$("$python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')"
  [[ -f "$py_include/Python.h" ]] \
    || sr_fail "Python headers not found at $py_include (Python.h is missing)." \
      "Install the development headers of $("$python" --version 2>&1) (e.g. python3-dev)."
  local files
  mapfile -t files < <(grep -rlE '/opt/python/cp3[0-9]+-cp3[0-9]+' \
    "$(sr_ros_prefix)/share" --include='*.cmake' 2>/dev/null || true)
  if ((${#files[@]})); then
    sed -i -E \
      -e "s#/opt/python/cp3[0-9]+-cp3[0-9]+/lib/python3\.[0-9]+/site-packages/numpy/(_core/)?include#$numpy_include#g" \
      -e "s#/opt/python/cp3[0-9]+-cp3[0-9]+/lib/python3\.[0-9]+/site-packages#$site#g" \
      -e "s#/opt/python/cp3[0-9]+-cp3[0-9]+/include/python3\.[0-9]+#$py_include#g" \
      "${files[@]}"
    sr_say "rewrote build-image paths in ${#files[@]} CMake files of the ROS wheels"
  fi
  local left
  left="$(grep -rlE '/opt/python/' "$(sr_ros_prefix)/share" --include='*.cmake' 2>/dev/null | head -3 || true)"
  [[ -z "$left" ]] || sr_fail "CMake files still name /opt/python after the rewrite:" $left
}

sr_env_lines() {
  # Shell lines that set up the run environment; printed by `./swarm-route env`.
  local mode="$1" q
  printf 'unset PYTHONHOME\n'
  if [[ "$mode" == system ]]; then
    if [[ "${ROS_DISTRO:-}" != jazzy ]]; then
      printf 'source %q\n' "$SR_SYSTEM_ROS_SETUP"
    fi
    printf 'export VIRTUAL_ENV=%q\n' "$SR_VENV"
    printf 'export PATH=%q:"$PATH"\n' "$SR_VENV/bin"
  else
    local prefix ld site libs=()
    prefix="$(sr_ros_prefix)"
    # The wheels' .pth hook (ros_wheels_bootstrapper) would otherwise re-exec every Python
    # process once to set LD_LIBRARY_PATH; set it here to the same folders and skip that.
    ld="$prefix/lib"
    for site in "$SR_VENV"/lib/python3.*/site-packages; do
      for q in "$site"/ros_*.libs; do
        if [[ -d "$q" ]]; then ld="$ld:$q"; fi
      done
    done
    printf 'export VIRTUAL_ENV=%q\n' "$SR_VENV"
    printf 'export PATH=%q:"$PATH"\n' "$SR_VENV/bin"
    printf 'export AMENT_PREFIX_PATH=%q\n' "$prefix"
    printf 'export CMAKE_PREFIX_PATH=%q\n' "$prefix"
    printf 'export LD_LIBRARY_PATH=%q"${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"\n' "$ld"
    printf 'export _ROS_WHEELS_BOOTSTRAP_COMPLETE=1\n'
    printf 'export RMW_IMPLEMENTATION=rmw_fastrtps_cpp\n'
  fi
  if [[ -f "$SR_ROOT/install/setup.bash" ]]; then
    printf 'source %q\n' "$SR_ROOT/install/setup.bash"
  fi
}

sr_activate() {
  # Load the run environment into the current shell (colcon's setup.bash is not set -u clean).
  local lines
  lines="$(sr_env_lines "$(sr_mode)")"
  set +u
  eval "$lines"
  set -u
}

# sr_activate costs 0.2 to 0.7 s a command (colcon's setup.bash runs Python and sources every
# package's hooks); its outcome is cached in .venv/swarm-route.env: the variables it sets and
# unsets, under a key of everything it reads. The files: the stamp, this script, colcon's
# setup scripts, each installed package's hooks, a system ROS's setup.bash. The incoming
# values: of SR_ENV_INPUTS and of every variable the last activation changed. Any of them
# different, and the cache is computed again.
SR_ENV_CACHE="$SR_VENV/swarm-route.env"
SR_ENV_INPUTS=(PATH PYTHONPATH PYTHONHOME LD_LIBRARY_PATH AMENT_PREFIX_PATH CMAKE_PREFIX_PATH
  COLCON_PREFIX_PATH PKG_CONFIG_PATH VIRTUAL_ENV ROS_DISTRO ROS_VERSION ROS_PYTHON_VERSION
  RMW_IMPLEMENTATION _ROS_WHEELS_BOOTSTRAP_COMPLETE SWARM_ROUTE_ROS SWARM_ROUTE_PYTHON
  COLCON_TRACE COLCON_PYTHON_EXECUTABLE AMENT_TRACE_SETUP_FILES AMENT_PYTHON_EXECUTABLE)

sr_env_key() {
  # The cache's key for the current shell; NAMES... are the variables the cache changes.
  # Usage: sr_env_key VALUES_OF EXPORTED NAMES... (VALUES_OF: the name of an associative
  # array of the incoming values, '' for the current shell's, not "sr_values"; EXPORTED: the
  # incoming shell's exported names, "compgen -e", '' for the current shell's). The exported
  # names count too: a variable the activation unsets changes nothing while it is not set.
  local values_of="${1:-sr_no_values}" exported="$2" name
  shift 2
  local -A sr_no_values=()
  local -n sr_values="$values_of"
  printf 'exported\n'
  if [[ -z "$exported" ]]; then compgen -e || true; else printf '%s\n' "$exported"; fi
  stat -L -c '%n %i %s %.9Y' "$SR_STAMP" "$SR_ROOT/tools/bootstrap.sh" "$SR_SYSTEM_ROS_SETUP" \
    "$SR_ROOT"/install/{setup.bash,local_setup.bash,_local_setup_util_sh.py} \
    "$SR_ROOT"/install/*/share/*/{package.dsv,hook/*} 2>/dev/null || true
  for name in "${SR_ENV_INPUTS[@]}" "$@"; do
    if [[ "$values_of" != sr_no_values ]]; then
      if [[ -v "sr_values[$name]" ]]; then
        printf '%s=%q\n' "$name" "${sr_values[$name]}"
      else
        printf '%s unset\n' "$name"
      fi
    elif [[ -v "$name" ]]; then
      printf '%s=%q\n' "$name" "${!name}"
    else
      printf '%s unset\n' "$name"
    fi
  done
}

sr_activate_cached() {
  # sr_activate, from the cache when its key is the current one (see SR_ENV_CACHE). The
  # cache is one file read at once (a writer replaces it whole): its first line names the
  # variables it changes, then comes its key, a line '--', and the lines that change them.
  # (Read as lines: bash's ${x#*pattern} on its 10 kB took 0.4 s.)
  local lines=() i key body
  if [[ -f "$SR_ENV_CACHE" ]] && mapfile -t lines <"$SR_ENV_CACHE" && ((${#lines[@]} > 1)); then
    for ((i = 1; i < ${#lines[@]}; i++)); do
      if [[ "${lines[i]}" == -- ]]; then break; fi
    done
    if ((i < ${#lines[@]})); then
      printf -v key '%s\n' "${lines[@]:1:i-1}"
      # shellcheck disable=SC2086  # the names are words
      if [[ "${key%$'\n'}" == "$(sr_env_key '' '' ${lines[0]})" ]]; then
        printf -v body '%s\n' "${lines[@]:i+1}"
        set +u
        eval "$body"
        set -u
        return
      fi
    fi
  fi
  sr_write_env_cache
}

sr_write_env_cache() {
  # Activate the slow way and write what it changed, with the key, to SR_ENV_CACHE.
  local -A before=() after=()
  local entry name changed=() lines=() exported
  exported="$(compgen -e)"
  while IFS= read -r -d '' entry; do before["${entry%%=*}"]="${entry#*=}"; done < <(env -0)
  sr_activate
  while IFS= read -r -d '' entry; do after["${entry%%=*}"]="${entry#*=}"; done < <(env -0)
  for name in "${!after[@]}"; do
    case "$name" in _|PWD|OLDPWD|SHLVL|*[!A-Za-z0-9_]*) continue ;; esac
    if [[ ! -v "before[$name]" || "${before[$name]}" != "${after[$name]}" ]]; then
      changed+=("$name")
      lines+=("export $name=$(printf '%q' "${after[$name]}")")
    fi
  done
  for name in "${!before[@]}"; do
    case "$name" in _|PWD|OLDPWD|SHLVL|*[!A-Za-z0-9_]*) continue ;; esac
    if [[ ! -v "after[$name]" ]]; then
      changed+=("$name")
      lines+=("unset $name")
    fi
  done
  local tmp="$SR_ENV_CACHE.$$"
  {
    printf '%s\n' "${changed[*]}"
    sr_env_key before "$exported" "${changed[@]}"
    printf -- '--\n'
    printf '%s\n' "${lines[@]}"
  } >"$tmp" 2>/dev/null && mv -f "$tmp" "$SR_ENV_CACHE" 2>/dev/null || rm -f "$tmp"
}

sr_colcon_build() {
  # A fresh environment: only the ROS prefix, none of a previous install/ overlay.
  # MAKEFLAGS: make's jobs without colcon's load limit (-l CPUs), under which a busy
  # machine compiled the message package one file at a time (docs/setup.md).
  if ! sr_run_step 3 "building the workspace (colcon)" "$SR_LOG/colcon.log" \
      "$SR_ROOT/log/latest_build/swarm_route_msgs/stdout.log" sr_colcon_in_env; then
    tail -n 20 "$SR_LOG/colcon.log" >&2
    sr_fail "colcon build failed." \
      "Summary: $SR_LOG/colcon.log" \
      "Per-package logs: $SR_ROOT/log/latest_build/swarm_route_msgs/stdout_stderr.log," \
      "  $SR_ROOT/log/python/latest_build/<package>/stdout_stderr.log (the Python packages)"
  fi
}

sr_colcon_in_env() {
  (
    unset COLCON_PREFIX_PATH PYTHONPATH
    export MAKEFLAGS="${MAKEFLAGS:--j$(nproc 2>/dev/null || echo 2)}"
    AMENT_PREFIX_PATH='' CMAKE_PREFIX_PATH=''
    set +u
    eval "$(sr_env_lines "$(sr_mode)" | grep -v 'install/setup.bash')"
    set -u
    cd "$SR_ROOT"
    local cmake_args=(-DPython3_EXECUTABLE="$SR_VENV/bin/python3" -DBUILD_TESTING=OFF)
    # The ROS wheels have no rosbag2 and no C++ node to serve: the C type supports the Python
    # messages use are enough. A system ROS keeps the C++ ones (ros2 bag loads them).
    if [[ "$(sr_mode)" == venv ]]; then
      cmake_args+=(-DSWARM_ROUTE_MSGS_CPP=OFF)
    fi
    # ccache, where the machine has it, makes a rebuild of the message package (a new build/)
    # compile nothing it compiled before.
    if command -v ccache >/dev/null 2>&1; then
      cmake_args+=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
    fi
    local common=(--symlink-install --base-paths src --build-base build --install-base install
      --event-handlers console_direct- console_cohesion- console_start_end+ summary+)
    # Two colcons at once: the message package, and the Python packages beside it. colcon
    # would build these after it (they run with its messages), but none needs it to build:
    # --packages-ignore makes it unknown to the second colcon. Under load they took 90 s after
    # the message package (docs/setup.md).
    colcon --log-base log build "${common[@]}" --packages-select swarm_route_msgs \
      --cmake-args "${cmake_args[@]}" &
    local msgs=$! status=0
    colcon --log-base log/python build "${common[@]}" --packages-ignore swarm_route_msgs \
      || status=$?
    wait "$msgs" || status=$?
    exit "$status"
  )
}

sr_warm_bytecode() {
  # Step 4 (swarm_route_tools/running/bytecode.py): every command and node runs under -O and
  # reads .opt-1.pyc; where PYTHONDONTWRITEBYTECODE is set Python never writes them, and each
  # process compiled all it imports again (a node's imports: 1.0 s of CPU, 0.45 s with them).
  (
    set +u
    eval "$(sr_env_lines "$(sr_mode)")"
    set -u
    unset PYTHONDONTWRITEBYTECODE
    cd "$SR_ROOT"
    python3 -O -m swarm_route_tools.running.bytecode
    python3 -m swarm_route_tools.running.bytecode
  )
}

sr_bootstrap() {
  # Bring .venv and install/ up to date with requirements.txt and src/; idempotent.
  local mode force="${1:-}" want
  mode="$(sr_mode)"
  mkdir -p "$SR_LOG"
  if [[ "$force" == --force ]]; then rm -f "$SR_STAMP"; fi
  local t0=$SECONDS
  sr_create_venv "$mode"
  local built=''
  if [[ "$(sr_stamp_value mode)" != "$mode" \
      || "$(sr_stamp_value requirements)" != "$(sr_requirements_hash)" ]]; then
    rm -f "$SR_STAMP"
    sr_pip_install "$mode"
    if [[ "$mode" == venv ]]; then sr_fix_wheel_cmake_paths; fi
    built=1
  fi
  if [[ -z "$(sr_stamp_value sources)" \
      || "$(sr_stamp_value sources)" != "$(sr_sources_hash)" \
      || ! -f "$SR_ROOT/install/setup.bash" ]]; then
    sr_colcon_build
    built=1
  fi
  if [[ -n "$built" ]] && ! sr_run_step 4 "writing the bytecode the commands and nodes import" \
      "$SR_LOG/bytecode.log" '' sr_warm_bytecode; then
    # Only speed is lost: each process then compiles what it imports.
    sr_say "warning: the bytecode was not written; see $SR_LOG/bytecode.log"
  fi
  want="$(sr_stamp_line)"
  printf '%s\n' "$want" >"$SR_STAMP"
  sr_say "bootstrap complete in $((SECONDS - t0)) s ($mode mode)"
}

sr_is_bootstrapped() {
  [[ -f "$SR_STAMP" && -f "$SR_ROOT/install/setup.bash" ]] \
    && [[ "$(cat "$SR_STAMP")" == "$(sr_stamp_line)" ]]
}

sr_ensure_bootstrapped() {
  sr_is_bootstrapped && return 0
  # Two commands started at once (two shells, a test run and a demo) must not build
  # together: the second waits for the first's build, then finds nothing left to do.
  mkdir -p "$SR_LOG"
  exec {sr_lock_fd}>"$SR_LOG/bootstrap.lock"
  if command -v flock >/dev/null; then
    flock "$sr_lock_fd"
  fi
  sr_is_bootstrapped || sr_bootstrap
  exec {sr_lock_fd}>&-
}
