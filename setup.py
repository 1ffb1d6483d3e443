"""
The package metadata is in setup.cfg. This file adds one build step: a built package (a wheel) carries copies of
the repository's top-level ``demos/`` and ``zoo_configs/`` as ``sb3_hgail/_data/demos`` and
``sb3_hgail/_data/zoo_configs``, every file under them, so that an install from a wheel finds its bundled
demonstrations and config (``sb3_hgail/paths.py``). An editable install reads them from the checkout.
"""

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

ROOT = Path(__file__).resolve().parent
# Kept in step with sb3_hgail.paths.DATA_FOLDERS (setup.py does not import the package).
DATA_FOLDERS = ("demos", "zoo_configs")
DATA_TARGET = Path("sb3_hgail", "_data")


class BuildPyWithData(build_py):
    """``build_py`` that also copies the top-level data folders into the built package (files, not links)."""

    def run(self) -> None:
        super().run()
        if getattr(self, "editable_mode", False):
            return  # an editable install reads demos/ and zoo_configs/ where they are
        target = Path(self.build_lib) / DATA_TARGET
        shutil.rmtree(target, ignore_errors=True)  # no file left over from an earlier build
        for name in DATA_FOLDERS:
            source = ROOT / name
            if not source.is_dir():
                raise FileNotFoundError(f"{source} is missing: a built sb3-hgail must carry it (see MANIFEST.in)")
            shutil.copytree(source, target / name, ignore=shutil.ignore_patterns("__pycache__", "*.py[cod]"))


setup(cmdclass={"build_py": BuildPyWithData})
