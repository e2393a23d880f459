"""Where the files a mission names are found: vehicle parameter files (``model``) by name in the
data directories (``pyharness.paths.data_dirs``) or by path, and shipped missions and campaigns
by name from any directory. Split from :mod:`pyharness.mission` (which re-exports these names),
so that the mission checker holds the rules and this module the look-ups."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Optional, Union

from pyharness import json_files, paths


def _is_name(name: str) -> bool:
    stem = name[:-5] if name.endswith(".json") else name
    return bool(stem) and "/" not in stem and "\\" not in stem and not stem.startswith(".")


def _document(path: Path) -> Any:
    """The document in @p path, None when there is none (unreadable, not JSON)."""
    try:
        return json_files.read(path)
    except (OSError, ValueError):  # Unreadable is a ValueError
        return None


def is_file(path: Path) -> bool:
    """@p path is a file; False also for a name no file can have (a NUL, a lone surrogate,
    longer than the system allows): a name from a document is not yet a path."""
    try:
        return path.is_file()
    except (OSError, ValueError):
        return False


def _is_parameter_file(path: Path) -> bool:
    document = _document(path)
    return isinstance(document, dict) and isinstance(document.get("bounds"), dict)


def _model_path(name: str, base_dir: Path) -> Optional[Path]:
    """The parameter file at path @p name (relative to @p base_dir), None if there is none."""
    if not name:
        return None
    try:
        path = (base_dir / Path(name).expanduser()).resolve()
    except (OSError, ValueError, RuntimeError):  # RuntimeError: "~nosuchuser" has no home
        return None
    return path if is_file(path) and _is_parameter_file(path) else None


def model_file(name: str) -> Optional[Path]:
    """The parameter file of a model: ``<name>.json`` (the suffix may be given) in the first
    data directory that has it (``pyharness.paths.data_dirs``), or @p name itself when it is
    the absolute path of a file (what the checker makes of a path in a mission)."""
    if not _is_name(name):
        path = Path(name)
        return path if path.is_absolute() and is_file(path) else None
    stem = name[:-5] if name.endswith(".json") else name
    return paths.find_data_file(f"{stem}.json")


def known_models() -> list[str]:
    """Names of the parameter files in the data directories (files with a "bounds" object)."""
    names: list[str] = []
    for directory in paths.data_dirs():
        for path in sorted(directory.glob("*.json")):
            if path.stem not in names and _is_parameter_file(path):
                names.append(path.stem)
    return names


def _is_document_with(path: Path, key: str) -> bool:
    document = _document(path)
    return isinstance(document, dict) and key in document


def _known(folder: str, key: str) -> list[str]:
    names: list[str] = []
    for directory in paths.data_dirs():
        for path in sorted((directory / folder).glob("*.json")):
            if path.stem not in names and _is_document_with(path, key):
                names.append(path.stem)
    return names


def known_missions() -> list[str]:
    """Names of the mission files in the data directories (files with "waypoints"), the names
    a missing mission file can be replaced with."""
    return _known("", "waypoints")


def known_campaigns() -> list[str]:
    """Names of the campaign files in the data directories' ``campaigns/`` (with
    "missions")."""
    return _known("campaigns", "missions")


def not_found(kind: str, names: list[str]) -> str:
    """The rule of a file that is neither a path nor a shipped name: "file not found" and the
    shipped names of that @p kind ("missions", "campaigns")."""
    return f"file not found (shipped {kind}: {', '.join(names) if names else 'none'})"


def shipped_file(given: Union[str, Path], folder: str = "") -> Optional[Path]:
    """A mission (or, with @p folder "campaigns", a campaign) file that does not exist as
    given, looked up in the data directories by its name: ``data/c_auv4_table2.json``,
    ``c_auv4_table2.json`` and ``c_auv4_table2`` all find the shipped Table 2 mission from any
    directory. None if there is no such file."""
    path = Path(given)
    if path.is_absolute():
        return None
    parts = list(path.parts)
    if parts and parts[0] == "data":
        parts = parts[1:]
    if folder and parts and parts[0] == folder:
        parts = parts[1:]
    if len(parts) != 1 or not _is_name(parts[0]):
        return None
    name = parts[0] if parts[0].endswith(".json") else f"{parts[0]}.json"
    return paths.find_data_file(f"{folder}/{name}" if folder else name)


def resolve_file(given: Union[str, Path], folder: str = "") -> Path:
    """@p given if it exists, else the shipped file of that name (:func:`shipped_file`), else
    @p given unchanged (so that reading it reports "file not found")."""
    path = Path(given)
    if is_file(path):
        return path
    return shipped_file(given, folder) or path


