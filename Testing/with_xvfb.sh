#!/usr/bin/env bash
# Runs a command under an X server of its own: with_xvfb.sh COMMAND [ARGS...]
#
# Every test process (and the demo and each benchmark) gets a private Xvfb, so no test can exhaust
# or slow down the display of another. Xvfb picks a free display number itself (-displayfd), so two
# of them starting at once cannot race for one number as `xvfb-run -a` does. -noreset: Xvfb otherwise
# resets when its last client disconnects and refuses connections meanwhile. A sanitizer's
# LD_PRELOAD is for the command, not for the X server.
set -euo pipefail

dir="$(mktemp -d "${TMPDIR:-/tmp}/sgvis-xvfb.XXXXXX")"
env -u LD_PRELOAD Xvfb -displayfd 3 -nolisten tcp -noreset -screen 0 1280x1024x24 \
  3>"$dir/display" >"$dir/log" 2>&1 </dev/null &
server=$!
cleanup() {
  kill "$server" 2>/dev/null || true
  wait "$server" 2>/dev/null || true
  rm -rf "$dir"
}
trap cleanup EXIT
# Should this script be killed outright (a ctest timeout), the server must not outlive it.
( while kill -0 $$ 2>/dev/null; do sleep 1; done; kill "$server" 2>/dev/null ) \
  >/dev/null 2>&1 </dev/null &
trap 'exit 130' INT
trap 'exit 143' TERM

# Xvfb writes the display number and a newline once it accepts connections.
listening() { [[ -s "$dir/display" && -z "$(tail -c 1 "$dir/display")" ]]; }
for ((tries = 0; tries < 300; ++tries)); do
  listening && break
  if ! kill -0 "$server" 2>/dev/null; then
    echo "with_xvfb.sh: Xvfb exited before it accepted connections:" >&2
    cat "$dir/log" >&2
    exit 1
  fi
  sleep 0.1
done
if ! listening; then
  echo "with_xvfb.sh: Xvfb did not start within 30 s" >&2
  exit 1
fi
export DISPLAY=":$(head -n 1 "$dir/display")"
unset XAUTHORITY
"$@"
