"""
Where the data that ships with the package lies: the repository's top-level ``demos/`` and ``zoo_configs/``.

In a checkout or an editable install they are read where they are, beside the ``sb3_hgail`` folder. A wheel
(or any non-editable install) carries copies of them in ``sb3_hgail/_data/``, made at build time by ``setup.py``;
when that folder exists it is the one used.
"""

from __future__ import annotations

import os
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
# What a built wheel carries: sb3_hgail/_data/demos and sb3_hgail/_data/zoo_configs.
INSTALLED_DATA_DIR = PACKAGE_DIR / "_data"
# The repository root, when the package is imported from a checkout (or an editable install of one).
CHECKOUT_DIR = PACKAGE_DIR.parent
# The top-level folders that setup.py copies into INSTALLED_DATA_DIR.
DATA_FOLDERS = ("demos", "zoo_configs")


def data_path(name: str) -> Path:
    """The folder ``name`` (one of :data:`DATA_FOLDERS`): the installed copy if there is one, else the checkout's."""
    if name not in DATA_FOLDERS:
        raise ValueError(f"unknown data folder {name!r}; the package ships {DATA_FOLDERS}")
    installed = INSTALLED_DATA_DIR / name
    return installed if installed.is_dir() else CHECKOUT_DIR / name


def is_installed_data(path: str | os.PathLike) -> bool:
    """Whether ``path`` lies in the installed package's copy of the data (site-packages: not a place to write)."""
    path = Path(path).resolve()
    return path == INSTALLED_DATA_DIR or INSTALLED_DATA_DIR in path.parents
