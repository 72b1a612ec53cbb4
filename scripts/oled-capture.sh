#!/usr/bin/env bash
# Captures the OLED of QEMU's lm3s6965evb as a PPM image.
#
# Usage: scripts/oled-capture.sh FIRMWARE.elf OUT.ppm
#
# Runs the firmware on `qemu-system-arm -machine lm3s6965evb` with no window
# and a monitor on a Unix socket, waits until the firmware prints the line
# `oled=ready` over semihosting (it has streamed its frame then, and loops),
# sends `screendump` on the monitor, waits until the image is complete
# (QEMU's 512x256 P6 image, the 128x64 screen magnified 4x), then `quit`.
# Prints the firmware's output. Fails with a message and a non-zero status
# when QEMU does not get that far within OLED_CAPTURE_TIMEOUT seconds
# (default 20), when the firmware exits before `oled=ready` or prints
# `panic`, or when no complete image arrives.
set -euo pipefail

usage() {
  echo "usage: $0 FIRMWARE.elf OUT.ppm" >&2
  exit 2
}
[ $# -eq 2 ] || usage
elf=$1
out=$2
limit=${OLED_CAPTURE_TIMEOUT:-20}
[ -f "$elf" ] || { echo "oled-capture: no firmware at $elf" >&2; exit 2; }
command -v qemu-system-arm >/dev/null || { echo "oled-capture: qemu-system-arm not found" >&2; exit 2; }
command -v python3 >/dev/null || { echo "oled-capture: python3 not found" >&2; exit 2; }

start=$SECONDS
start_ns=$(date +%s%N)
work=$(mktemp -d)
sock=$work/monitor.sock
log=$work/stdout
err=$work/stderr
# QEMU writes here; the image is copied to OUT once it is complete, so OUT
# never holds a partial capture and its path may hold any character.
shot=$work/screen.ppm
qemu_pid=
cleanup() {
  if [ -n "$qemu_pid" ] && kill -0 "$qemu_pid" 2>/dev/null; then
    # `timeout` passes the signal on to QEMU.
    kill "$qemu_pid" 2>/dev/null || true
    wait "$qemu_pid" 2>/dev/null || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT

fail() {
  echo "--- firmware output" >&2
  cat "$log" >&2 || true
  if [ -s "$err" ]; then
    echo "--- qemu stderr" >&2
    cat "$err" >&2
  fi
  echo "oled-capture: $*" >&2
  exit 1
}

rm -f "$out"
# Created here, not by the background job's redirection, so the loop below
# never looks for a file that is not there yet.
: >"$log"
timeout "$limit" qemu-system-arm -machine lm3s6965evb -display none \
  -monitor "unix:$sock,server,nowait" \
  -semihosting-config enable=on,target=native \
  -kernel "$elf" >"$log" 2>"$err" </dev/null &
qemu_pid=$!

# The firmware is ready when it has printed the line `oled=ready`.
while :; do
  if grep -q panic "$log"; then
    fail "the firmware panicked"
  fi
  if grep -qx 'oled=ready' "$log"; then
    break
  fi
  if ! kill -0 "$qemu_pid" 2>/dev/null; then
    status=0
    wait "$qemu_pid" || status=$?
    qemu_pid=
    if [ "$status" -eq 124 ]; then
      fail "timed out after ${limit} s waiting for oled=ready"
    fi
    fail "QEMU exited with status $status before the firmware printed oled=ready"
  fi
  if ((SECONDS - start >= limit)); then
    fail "timed out after ${limit} s waiting for oled=ready"
  fi
  sleep 0.02
done

# The monitor dialogue: wait for the prompt, ask for the screen, wait for the
# prompt again (the command has run then) and for the whole image, then quit.
remaining=$((limit - (SECONDS - start)))
((remaining > 0)) || remaining=1
python3 - "$sock" "$shot" "$remaining" <<'EOF' || fail "no complete capture from the monitor"
import os
import socket
import sys
import time

sock_path, shot, limit = sys.argv[1], sys.argv[2], float(sys.argv[3])
deadline = time.monotonic() + limit
PROMPT = b"(qemu) "
WIDTH, HEIGHT = 512, 256


def left():
    t = deadline - time.monotonic()
    if t <= 0:
        sys.exit("oled-capture: timed out talking to the QEMU monitor")
    return t


def read_until_prompt(s, buf=b""):
    while PROMPT not in buf:
        s.settimeout(left())
        chunk = s.recv(4096)
        if not chunk:
            sys.exit("oled-capture: the QEMU monitor closed")
        buf += chunk
    return buf


def ppm_complete(path):
    try:
        with open(path, "rb") as f:
            data = f.read()
    except FileNotFoundError:
        return False
    fields = data.split(maxsplit=4)
    if len(fields) < 5 or fields[0] != b"P6":
        return False
    w, h, maxval = int(fields[1]), int(fields[2]), int(fields[3])
    if (w, h, maxval) != (WIDTH, HEIGHT, 255):
        sys.exit(f"oled-capture: capture is {w}x{h} (max {maxval}), not {WIDTH}x{HEIGHT}")
    header = len(data) - len(fields[4])
    return len(data) == header + w * h * 3


s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
while True:
    try:
        s.connect(sock_path)
        break
    except (FileNotFoundError, ConnectionRefusedError):
        left()
        time.sleep(0.02)
read_until_prompt(s)
s.sendall(f"screendump {shot}\n".encode())
reply = read_until_prompt(s).split(b"\n", 1)[-1].lower()
if b"error" in reply or b"could not" in reply:
    sys.exit("oled-capture: screendump failed: " + reply.decode(errors="replace"))
while not ppm_complete(shot):
    left()
    time.sleep(0.02)
s.sendall(b"quit\n")
s.settimeout(left())
try:
    while s.recv(4096):
        pass
except (ConnectionResetError, socket.timeout):
    pass
EOF

status=0
wait "$qemu_pid" || status=$?
qemu_pid=
if grep -q panic "$log"; then
  fail "the firmware panicked"
fi
[ "$status" -eq 0 ] || fail "QEMU exited with status $status after quit"
[ -s "$shot" ] || fail "no capture at $shot"
cp "$shot" "$out"
cat "$log"
elapsed_ms=$((($(date +%s%N) - start_ns) / 1000000))
echo "oled-capture: $out ($(stat -c %s "$out") bytes, 512x256) in ${elapsed_ms} ms" >&2
