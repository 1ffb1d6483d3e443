"""
Sweeps on a shared study: `-optimize` workers as separate processes against a real PostgreSQL server, which the
test starts on a free local port from the Debian package's binaries and stops afterwards.
"""

import glob
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

import optuna
import pytest
from optuna.trial import TrialState

from sb3_hgail.zoo import HEARTBEAT_ENV_VAR

STUDY = "hgail-shared"
TRIAL = ["--algo", "hgail", "--env", "MountainToyCar-v1", "-optimize", "--study-name", STUDY, "--n-evaluations", "2",
         "--eval-episodes", "2", "--sampler", "random", "--pruner", "none", "--no-optim-plots", "--num-threads", "1",
         "--verbose", "0", "-params", "n_envs:1", "pretrain_epochs:1", "pretrain_transition_steps:5"]  # fmt: skip


def postgres_bin() -> Path | None:
    """The folder of the Debian package's server binaries (initdb, pg_ctl), the newest version installed."""
    found = sorted(glob.glob("/usr/lib/postgresql/*/bin/initdb"), key=lambda p: int(Path(p).parts[4]))
    if found:
        return Path(found[-1]).parent
    initdb = shutil.which("initdb")
    return Path(initdb).parent if initdb else None


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


@pytest.fixture(scope="module")
def postgres_url():
    """A PostgreSQL server of the test's own, with one empty database; its URL."""
    bin_dir = postgres_bin()
    if bin_dir is None:
        if os.environ.get("CI"):
            pytest.fail("no PostgreSQL server binaries: .ci/run installs Debian's postgresql package")
        pytest.skip("no PostgreSQL server binaries (apt-get install postgresql)")
    # The server refuses to run as root; as root, run it as the package's postgres user, in a folder it owns.
    as_user = ["runuser", "-u", "postgres", "--"] if os.geteuid() == 0 else []
    folder = Path(tempfile.mkdtemp(prefix="sb3-hgail-pg-"))
    if as_user:
        shutil.chown(folder, "postgres")
    data, port = folder / "data", free_port()

    def run(*command):
        subprocess.run([*as_user, *command], check=True, capture_output=True, cwd=folder)

    run(str(bin_dir / "initdb"), "-D", str(data), "-U", "postgres", "--auth=trust", "--no-locale", "-E", "UTF8")
    options = f"-p {port} -k {folder} -c listen_addresses=127.0.0.1"
    run(str(bin_dir / "pg_ctl"), "-D", str(data), "-o", options, "-l", str(folder / "server.log"), "-w", "start")
    try:
        run(str(bin_dir / "createdb"), "-h", "127.0.0.1", "-p", str(port), "-U", "postgres", "optuna")
        yield f"postgresql://postgres@127.0.0.1:{port}/optuna"
    finally:
        run(str(bin_dir / "pg_ctl"), "-D", str(data), "-m", "immediate", "stop")
        shutil.rmtree(folder, ignore_errors=True)


def worker(storage: str, log_folder: Path, *args: str) -> subprocess.Popen:
    """One `python -m sb3_hgail.train -optimize` process on the shared study, with a 1 s heartbeat."""
    env = {**os.environ, HEARTBEAT_ENV_VAR: "1"}
    command = [sys.executable, "-m", "sb3_hgail.train", *TRIAL, "--storage", storage, "-f", str(log_folder), *args]
    return subprocess.Popen(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def finish(process: subprocess.Popen) -> str:
    out, _ = process.communicate(timeout=300)
    assert process.returncode == 0, out[-3000:]
    return out


def test_two_workers_fill_one_study_and_a_killed_workers_trial_is_failed(postgres_url, tmp_path):
    # Two processes, one study: 4 trials in all, each run by one worker and reported once.
    cap = ["-n", "512", "--max-total-trials", "4"]
    workers = [worker(postgres_url, tmp_path / f"w{i}", *cap, "--seed", str(i)) for i in range(2)]
    for process in workers:
        finish(process)
    study = optuna.load_study(study_name=STUDY, storage=postgres_url)
    trials = study.get_trials()
    # MaxTrialsCallback stops a worker once 4 are done or running; two workers starting a trial at once may add one.
    assert len(trials) in (4, 5) and all(t.state == TrialState.COMPLETE for t in trials), [t.state for t in trials]
    assert sorted(t.number for t in trials) == list(range(len(trials)))
    for trial in trials:  # one report per evaluation, numbered 1, 2, ...; the value is the last evaluation's
        steps = sorted(trial.intermediate_values)
        assert steps == list(range(1, len(steps) + 1)) and trial.value == trial.intermediate_values[steps[-1]]
    reports = [list((tmp_path / f"w{i}" / "hgail").glob("report_*.csv")) for i in range(2)]
    assert all(len(r) == 1 for r in reports), "each worker ran and wrote its report"
    before = {t.number: t.value for t in trials}

    # A worker killed inside a trial leaves it RUNNING ...
    slow = worker(postgres_url, tmp_path / "killed", "-n", "100000", "--max-total-trials", "10", "--seed", "2")
    deadline = time.time() + 120
    while not study.get_trials(states=(TrialState.RUNNING,)):
        assert time.time() < deadline and slow.poll() is None, "the worker never started its trial"
        time.sleep(0.5)
    # Its heartbeat thread writes a first beat just after the trial starts; a trial killed before that has no heartbeat,
    # and optuna never counts it stale. Two intervals later it has beaten.
    time.sleep(2)
    assert slow.poll() is None, "the worker ended inside its trial"
    slow.send_signal(signal.SIGKILL)
    slow.wait()
    (running,) = study.get_trials(states=(TrialState.RUNNING,))
    time.sleep(3)  # past the grace period of two missed heartbeats

    # ... until the next worker on the study marks it failed, and continues the study where it was: with a cap of
    # one more trial than were done, the dead worker's trial does not count as the one still running.
    cap = ["-n", "512", "--max-total-trials", str(len(trials) + 1)]
    finish(worker(postgres_url, tmp_path / "again", *cap, "--seed", "3"))
    after = optuna.load_study(study_name=STUDY, storage=postgres_url).get_trials()
    assert after[running.number].state == TrialState.FAIL
    assert not [t for t in after if t.state == TrialState.RUNNING]
    assert {t.number: t.value for t in after if t.number in before} == before, "earlier trials kept"
    new = [t for t in after if t.number > running.number]
    assert len(new) == 1 and new[0].state == TrialState.COMPLETE

    # optuna-dashboard, pointed at the same URL, shows the study and every trial in it.
    port = free_port()
    dashboard = [Path(sys.executable).parent / "optuna-dashboard", postgres_url, "--host", "127.0.0.1", "--port", str(port)]
    with subprocess.Popen(dashboard, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) as server:
        try:
            studies = get_json(f"http://127.0.0.1:{port}/api/studies", server)["study_summaries"]
            (shown,) = [s for s in studies if s["study_name"] == STUDY]
            shown_trials = get_json(f"http://127.0.0.1:{port}/api/studies/{shown['study_id']}", server)["trials"]
        finally:
            server.terminate()
    assert sorted((t["number"], t["state"]) for t in shown_trials) == [(t.number, t.state.name.capitalize()) for t in after]


def get_json(url: str, server: subprocess.Popen, timeout: float = 60) -> dict:
    """GET ``url`` as JSON, waiting for the server to come up."""
    deadline = time.time() + timeout
    while True:
        try:
            with urllib.request.urlopen(url, timeout=5) as reply:
                return json.load(reply)
        except OSError:
            assert time.time() < deadline and server.poll() is None, f"no answer from {url}"
            time.sleep(0.5)
