"""`raymarch ARGS` through main() of harness.cli.main, in this process, with what it writes to stdout
and stderr (the Python streams and file descriptors 1 and 2, so a render worker's output too)
returned as subprocess.run would return it. A fresh interpreter per command costs about half a
CPU-second; the tests of the program itself (its exit code through run(), Ctrl-C, start-up) keep
running it as a subprocess."""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile

from harness.cli.main import main
from harness.paths import REPO_ROOT


def raymarch_in_process(*args: object) -> subprocess.CompletedProcess:
    argv = [str(a) for a in args]
    sys.stdout.flush()
    sys.stderr.flush()
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        saved_fds, saved_streams, saved_cwd = (os.dup(1), os.dup(2)), (sys.stdout, sys.stderr), os.getcwd()
        os.dup2(out.fileno(), 1)
        os.dup2(err.fileno(), 2)
        sys.stdout = open(1, "w", closefd=False)  # closed below; the descriptor stays
        sys.stderr = open(2, "w", closefd=False)
        try:
            os.chdir(REPO_ROOT)
            try:
                code = main(argv)
            except SystemExit as exc:  # argparse's exit for bad usage, as the program exits
                code = exc.code if isinstance(exc.code, int) else 1
        finally:
            sys.stdout.close()
            sys.stderr.close()
            sys.stdout, sys.stderr = saved_streams
            os.dup2(saved_fds[0], 1)
            os.dup2(saved_fds[1], 2)
            os.close(saved_fds[0])
            os.close(saved_fds[1])
            os.chdir(saved_cwd)
        out.seek(0)
        err.seek(0)
        stdout, stderr = out.read().decode(), err.read().decode()
    return subprocess.CompletedProcess(["raymarch", *argv], code, stdout, stderr)
