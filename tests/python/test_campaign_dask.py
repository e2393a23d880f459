"""A campaign on a real Dask cluster gives the local results: a ``dask scheduler`` and two
``dask worker`` processes on 127.0.0.1 (separate processes, as on a cluster), a small campaign
through ``python -m pyharness campaign --scheduler``, compared record by record and summary for
summary with the local run. Runs once (in the double suite: the campaign's real type is in its
file, not in the suite's). Every process is torn down, with bounded timeouts."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from pyharness import Native, paths
from pyharness import campaign_runs as cr
from pyharness import campaign_summary

pytest.importorskip("distributed")

START_TIMEOUT = 60.0
RUN_TIMEOUT = 300


def _dask_command() -> list[str]:
    exe = shutil.which("dask")
    return [exe] if exe else [sys.executable, "-m", "dask"]


def _stop(processes: list[subprocess.Popen]) -> None:
    for p in reversed(processes):
        if p.poll() is None:
            p.terminate()
    for p in reversed(processes):
        try:
            p.wait(timeout=15)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait(timeout=15)


@pytest.fixture
def cluster(tmp_path: Path, lib: Native) -> Iterator[str]:
    if lib.real != "double":
        pytest.skip("the Dask comparison runs once, in the double suite")
    from distributed import Client
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(paths.REPO_ROOT),
                                                      env.get("PYTHONPATH")]))
    env["AUVMPC_BUILD_DIR"] = str(paths.build_dir())
    env["AUVMPC_DATA_DIR"] = str(paths.data_dir())
    scheduler_file = tmp_path / "scheduler.json"
    logs = [open(tmp_path / f"dask{i}.log", "w") for i in range(3)]
    processes: list[subprocess.Popen] = []
    try:
        processes.append(subprocess.Popen(
            [*_dask_command(), "scheduler", "--host", "127.0.0.1", "--port", "0",
             "--no-dashboard", "--scheduler-file", str(scheduler_file)],
            env=env, stdout=logs[0], stderr=subprocess.STDOUT, cwd=tmp_path))
        deadline = time.monotonic() + START_TIMEOUT
        while not scheduler_file.is_file() and time.monotonic() < deadline:
            time.sleep(0.2)
        assert scheduler_file.is_file(), (tmp_path / "dask0.log").read_text()
        for i in (1, 2):
            processes.append(subprocess.Popen(
                [*_dask_command(), "worker", "--scheduler-file", str(scheduler_file),
                 "--host", "127.0.0.1", "--nworkers", "1", "--nthreads", "1",
                 "--no-dashboard", "--name", f"w{i}", "--local-directory",
                 str(tmp_path / f"w{i}")],
                env=env, stdout=logs[i], stderr=subprocess.STDOUT, cwd=tmp_path))
        address = json.loads(scheduler_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        with Client(address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=START_TIMEOUT)
        yield address
    finally:
        _stop(processes)
        for log in logs:
            log.close()


def test_a_campaign_on_dask_gives_the_local_results(tmp_path: Path, cluster: str) -> None:
    doc = json.loads((paths.data_dir() / "c_auv4_table2.json").read_text())
    doc["name"] = "table2_first_legs"
    doc["waypoints"] = doc["waypoints"][:5]
    (tmp_path / "short.json").write_text(json.dumps(doc))
    campaign = {"name": "dask_small", "missions": ["short.json"], "guidance": ["los", "pp"],
                "preset": ["default"], "real": ["double"], "draws": 4, "seed": 3,
                "base": {"actuators": {"rudder_rate_deg_s": 10.0, "thrust_tau_s": 1.0},
                         "sensors": {"state_noise": {"position_m": 0.5, "heading_deg": 0.5}}},
                "vary": {"plant.scale.*": {"uniform": [0.8, 1.2]},
                         "current.speed": {"uniform": [0.0, 0.3]}}}
    path = tmp_path / "campaign.json"
    path.write_text(json.dumps(campaign))
    command = [sys.executable, "-m", "pyharness", "campaign", str(path), "--no-plots"]
    remote = subprocess.run([*command, "--out", str(tmp_path / "dask"), "--scheduler", cluster],
                            capture_output=True, text=True, timeout=RUN_TIMEOUT)
    assert remote.returncode == 0, remote.stderr
    local = subprocess.run([*command, "--out", str(tmp_path / "local"), "--workers", "1"],
                           capture_output=True, text=True, timeout=RUN_TIMEOUT)
    assert local.returncode == 0, local.stderr
    a = sorted(campaign_summary.read_records(tmp_path / "dask" / "runs.jsonl"), key=lambda r: r["key"])
    b = sorted(campaign_summary.read_records(tmp_path / "local" / "runs.jsonl"), key=lambda r: r["key"])
    assert len(a) == len(b) == 8
    assert [cr.comparable(r) for r in a] == [cr.comparable(r) for r in b]
    # the runs ran in the worker processes (one or both), not in the client
    pids = {r["timing"]["pid"] for r in a}
    assert 1 <= len(pids) <= 2 and not pids & {r["timing"]["pid"] for r in b}
    assert json.loads((tmp_path / "dask" / "summary.json").read_text()) == \
        json.loads((tmp_path / "local" / "summary.json").read_text())
