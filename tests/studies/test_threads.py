"""One BLAS thread inside sweep tasks and pool workers, for a user who sets no thread
variable (a threaded OpenBLAS on the small matrices of two workers took four times the CPU)."""

import json
import os
import subprocess
import sys

import pytest

SCRIPT = r"""
import json, os
import threadpoolctl

def blas_threads():
    return max(i["num_threads"] for i in threadpoolctl.threadpool_info()
               if i["user_api"] == "blas")

import ayd_ss.studies.sweep.tasks as tasks
from ayd_ss.studies.sweep import sweep

initial = blas_threads()
inside = []
real = tasks._compute_chunk

def spy(*args, **kwargs):
    inside.append(blas_threads())
    return real(*args, **kwargs)

tasks._compute_chunk = spy
sweep([100.0, 200.0], k=[1e7], c=[5e5], jobs=1)
after = blas_threads()

from ayd_ss.studies._workers import worker_init
worker_init(os.getppid())  # what a pool worker runs first
print(json.dumps({"initial": initial, "inside": inside, "after": after,
                  "worker": blas_threads()}))
"""


def test_sweep_tasks_and_workers_use_one_blas_thread_without_environment_variables():
    env = {k: v for k, v in os.environ.items()
           if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")}
    proc = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True,
                          env=env, timeout=600)
    assert proc.returncode == 0, proc.stderr
    got = json.loads(proc.stdout.strip().splitlines()[-1])
    if got["initial"] == 1:
        pytest.skip("a one-core machine: BLAS is single-threaded anyway")
    assert got["inside"] and set(got["inside"]) == {1}, got
    assert got["after"] == got["initial"], got  # the caller's setting is restored
    assert got["worker"] == 1, got
