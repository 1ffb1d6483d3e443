"""The manifest beside each demonstration folder: where the demonstrations come from, and checksums of the files."""

from __future__ import annotations

import json
import os
import platform
import subprocess
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any

import numpy as np

from sb3_hgail.demos.experts import sha256_file
from sb3_hgail.paths import CHECKOUT_DIR

MANIFEST_SUFFIX = ".manifest.json"
VERSIONED_PACKAGES = (
    "numpy",
    "torch",
    "gymnasium",
    "stable-baselines3",
    "sb3-contrib",
    "imitation",
    "datasets",
    "rl-zoo3",
    "sb3-hgail",
)


def manifest_path(folder: str | os.PathLike) -> Path:
    """``<folder>.manifest.json``, the manifest of the demonstration folder ``folder``."""
    folder = Path(folder)
    return folder.with_name(folder.name + MANIFEST_SUFFIX)


def package_versions() -> dict[str, str]:
    """
    The versions of Python and of the packages that make and read the demonstrations, and, when the package runs
    from a git checkout, its commit (``sb3-hgail-commit``), so that files made across commits say which made what.
    """
    versions = {"python": platform.python_version()}
    for package in VERSIONED_PACKAGES:
        try:
            versions[package] = version(package)
        except PackageNotFoundError:
            versions[package] = "not installed"
    commit = source_commit()
    return versions if commit is None else {**versions, "sb3-hgail-commit": commit}


def source_commit() -> str | None:
    """
    The checkout's git commit, with ``+dirty`` when the package's code or the zoo config that the benchmark reads
    differ from it; ``None`` outside one. (The demonstrations carry their own checksums in their manifests, and
    ``make demos`` writes new ones before it records the commit.)
    """
    if not (CHECKOUT_DIR / ".git").exists():  # an installed wheel
        return None
    git = ["git", "-C", str(CHECKOUT_DIR)]
    try:
        commit = subprocess.run([*git, "rev-parse", "HEAD"], capture_output=True, text=True, timeout=10, check=True)
        changed = subprocess.run(
            [*git, "status", "--porcelain", "--untracked-files=no", "--", "sb3_hgail", "zoo_configs"],
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return commit.stdout.strip() + ("+dirty" if changed.stdout.strip() else "")


def folder_checksums(folder: str | os.PathLike) -> dict[str, str]:
    """The sha256 of every file in ``folder`` (recursively), by path relative to it."""
    folder = Path(folder)
    return {path.relative_to(folder).as_posix(): sha256_file(path) for path in sorted(folder.rglob("*")) if path.is_file()}


def trajectory_stats(trajectories: list) -> dict[str, Any]:
    """Counts, lengths and returns of a list of trajectories, as the manifest reports them."""
    lengths = np.array([len(t) for t in trajectories])
    returns = np.array([float(np.sum(t.rews)) for t in trajectories])
    return {
        "n_episodes": len(trajectories),
        "n_steps": int(lengths.sum()),
        "mean_length": float(lengths.mean()),
        "min_length": int(lengths.min()),
        "max_length": int(lengths.max()),
        "mean_return": float(returns.mean()),
        "std_return": float(returns.std()),
    }


def write_manifest(folder: str | os.PathLike, manifest: dict[str, Any]) -> Path:
    """Write ``manifest`` beside ``folder`` with the checksums of the folder's files added; return its path."""
    manifest = {**manifest, "files": folder_checksums(folder)}
    path = manifest_path(folder)
    path.write_text(json.dumps(manifest, indent=2) + "\n")
    return path


def read_manifest(folder: str | os.PathLike) -> dict[str, Any]:
    """The manifest of the demonstration folder ``folder``."""
    path = manifest_path(folder)
    if not path.is_file():
        raise FileNotFoundError(f"no manifest for the demonstrations in {folder} (looked for {path})")
    return json.loads(path.read_text())


def verify_manifest(folder: str | os.PathLike, trajectories: list | None = None) -> dict[str, Any]:
    """
    Check that the manifest of ``folder`` matches its files (checksums) and, if given, the loaded trajectories.

    :param folder: a demonstration folder written with its manifest
    :param trajectories: the trajectories loaded from it, to compare with the manifest's counts
    :return: the manifest
    :raises ValueError: naming each mismatch
    """
    manifest = read_manifest(folder)
    problems = []
    found = folder_checksums(folder)
    if found != manifest["files"]:
        changed = sorted(set(found) ^ set(manifest["files"]) | {k for k in found if manifest["files"].get(k) != found[k]})
        problems.append(f"files differ from the manifest's checksums: {changed}")
    if trajectories is not None:
        stats = trajectory_stats(trajectories)
        for key in ("n_episodes", "n_steps", "min_length", "max_length"):
            if stats[key] != manifest["demonstrations"][key]:
                problems.append(f"{key} is {stats[key]}, the manifest says {manifest['demonstrations'][key]}")
    if problems:
        raise ValueError(f"the demonstrations in {folder} do not match {manifest_path(folder)}: " + "; ".join(problems))
    return manifest
