#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The screen on a terminal that hangs up with no SIGHUP reaching it.

  usage: hangup.py PROGRAM DESIGN

PROGRAM runs on a pseudo-terminal in a process group of its own (not the
terminal's foreground group, as a pane's program can end up: the hangup's
SIGHUP goes to the foreground group and the session leader only).  Once it
has drawn, the terminal is closed.  Prints "exited STATUS" when the program
has left, or "still running" after a 60 s guard (a program that spins on the
dead terminal never leaves); exit status 0 when it left.
"""
import os
import pty
import select
import signal
import sys
import time

prog, design = sys.argv[1], sys.argv[2]
rfd, wfd = os.pipe()
pid, fd = pty.fork()
if pid == 0:
    os.close(rfd)
    signal.signal(signal.SIGTTIN, signal.SIG_IGN)
    signal.signal(signal.SIGTTOU, signal.SIG_IGN)
    c = os.fork()
    if c == 0:
        os.setpgid(0, 0)
        os.environ["TERM"] = "xterm"
        os.execv(prog, [prog, design])
    os.write(wfd, b"%d\n" % c)
    time.sleep(600)
    os._exit(0)
os.close(wfd)
child = int(os.read(rfd, 64).split()[0])
# wait until it has drawn (its first output), then hang the terminal up
drawn = b""
while b"deploy" not in drawn:
    r, _, _ = select.select([fd], [], [], 60)
    if not r:
        break
    try:
        drawn += os.read(fd, 65536)
    except OSError:
        break
os.close(fd)
os.kill(pid, signal.SIGKILL)
os.waitpid(pid, 0)
end = time.time() + 60
while time.time() < end:
    try:
        st = open("/proc/%d/stat" % child).read().split()
    except FileNotFoundError:
        print("exited")
        sys.exit(0)
    if st[2] == "Z":
        print("exited")
        sys.exit(0)
    time.sleep(0.05)
print("still running")
os.kill(child, signal.SIGKILL)
sys.exit(1)
