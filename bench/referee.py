"""What the comparison scripts in bench/ share: timing a whole process, and the environment a peer
runs in (this shell's OPENBLAS_* variables tune OpenBLAS for another CPU and slow a peer down)."""
import os
import resource
import subprocess
import sys
import time


def timed(command, env):
    """Wall and CPU seconds (user + system) of one whole process; exits with its error output if
    it fails."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run(command, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        sys.exit(f"{command[0]} failed with exit status {done.returncode}:\n{done.stderr[-2000:]}")
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def peer_environment():
    """This process's environment without OPENBLAS_*, and the names removed."""
    removed = sorted(k for k in os.environ if k.startswith("OPENBLAS_"))
    return {k: v for k, v in os.environ.items() if k not in removed}, removed
