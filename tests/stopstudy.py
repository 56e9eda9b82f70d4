#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""stopstudy: run a command with its stderr on a pseudo-terminal, wait for a
marker in what it writes there, send it a signal, and report how it ended.

  usage: stopstudy.py DIR MARKER SIGNAL -- COMMAND...

The command runs in DIR with DEPLOYSIM_PROGRESS_AFTER=0 (its progress line
from the first run) and SIGINT, SIGTERM, SIGHUP at their default actions.
SIGNAL "none" sends nothing.  The wait is for the marker (a bytes
substring), never for time; a guard of 120 s only stops a hang.  Prints
one JSON object: {"status": N or -SIG, "seen": bool, "err": text (the
pty's, progress lines included), "left": [temporary files in DIR]}; stdout
goes to DIR/stdout."""
import json
import os
import pty
import re
import select
import signal
import subprocess
import sys
import time

TEMP = re.compile(r'\.[A-Za-z0-9]{6}$')


def main():
    args = sys.argv[1:]
    folder, marker, signame = args[0], args[1].encode(), args[2]
    cmd = args[args.index('--') + 1:]

    def child():
        for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
            signal.signal(s, signal.SIG_DFL)
        os.setsid()  # the pty's session: no SIGHUP from ours

    master, slave = pty.openpty()
    env = dict(os.environ, DEPLOYSIM_PROGRESS_AFTER='0')
    with open(os.path.join(folder, 'stdout'), 'wb') as out:
        p = subprocess.Popen(cmd, cwd=folder, stdout=out, stderr=slave, stdin=subprocess.DEVNULL,
                             env=env, preexec_fn=child)
    os.close(slave)
    seen, sent, buf = False, False, b''
    guard = time.monotonic() + 120
    while time.monotonic() < guard:
        r, _, _ = select.select([master], [], [], 0.5)
        if r:
            try:
                chunk = os.read(master, 65536)
            except OSError:
                chunk = b''
            if not chunk:
                break
            buf += chunk
        if not seen and marker in buf:
            seen = True
            if signame != 'none':
                p.send_signal(getattr(signal, 'SIG' + signame))
                sent = True
        if p.poll() is not None and not r:
            break
    if p.poll() is None:
        p.kill()
    rc = p.wait()
    os.close(master)
    left = sorted(n for n in os.listdir(folder) if TEMP.search(n))
    print(json.dumps({'status': rc, 'seen': seen, 'sent': sent, 'err': buf.decode('utf-8', 'replace'),
                      'left': left}))


if __name__ == '__main__':
    main()
