"""The lock (requirements/*.txt, compiled by scripts/lock) agrees with pyproject.toml,
and the environment the tests run in is exactly the lock.

pyproject.toml keeps ranges for people who install the lab into their own
environment; scripts/setup.sh installs the lock, so the README's two commands
give every user the versions the suite passed with."""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from importlib import metadata

import pytest
from packaging.markers import Marker
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name
from packaging.version import Version

from tests.conftest import ROOT

# hatchling's editable install asks for this (scripts/lock adds it to the build's inputs).
EDITABLE_BUILD = "editables~=0.3"


@dataclass(frozen=True)
class Pin:
    name: str
    version: Version
    marker: Marker | None
    via: str

    def applies(self) -> bool:
        return self.marker is None or self.marker.evaluate()


def read_lock(text: str) -> list[Pin]:
    pins = []
    for line in text.splitlines():
        spec, _, via = line.partition("#")
        if not spec.strip():
            continue
        req = Requirement(spec.strip())
        [clause] = req.specifier  # a lock pins: exactly one ==
        assert clause.operator == "==", line
        pins.append(Pin(canonicalize_name(req.name), Version(clause.version), req.marker,
                        via.strip()))
    return pins


def wanted(pyproject: dict[str, object], *, test: bool) -> list[Requirement]:
    """What pyproject.toml asks for: the lab's dependencies, the build backend,
    and for the test lock the test extra."""
    project = pyproject["project"]
    build = pyproject["build-system"]
    assert isinstance(project, dict) and isinstance(build, dict)
    names = [*project["dependencies"], *build["requires"], EDITABLE_BUILD]
    if test:
        names += project["optional-dependencies"]["test"]
    return [Requirement(n) for n in names]


def disagreements(pyproject: dict[str, object], lock: list[Pin], *, test: bool) -> list[str]:
    """Every way the lock and pyproject.toml disagree, one line each."""
    problems = []
    requirements = wanted(pyproject, test=test)
    by_name: dict[str, list[Pin]] = {}
    for pin in lock:
        by_name.setdefault(pin.name, []).append(pin)
    for req in requirements:
        pins = by_name.get(canonicalize_name(req.name), [])
        if not pins:
            problems.append(f"{req.name}: in pyproject.toml, not in the lock")
        problems += [f"{req.name}: locked {p.version}, outside {req.specifier}"
                     for p in pins if not req.specifier.contains(p.version, prereleases=True)]
    direct = {canonicalize_name(r.name) for r in requirements}
    problems += [f"{p.name}: locked for pyproject.toml, which no longer asks for it"
                 for p in lock if "pyproject.toml" in p.via and p.name not in direct]
    return problems


def _pyproject() -> dict[str, object]:
    return tomllib.loads((ROOT / "pyproject.toml").read_text())


def _lock(name: str) -> list[Pin]:
    return read_lock((ROOT / "requirements" / name).read_text())


@pytest.mark.parametrize("name", ["run.txt", "test.txt"])
def test_the_lock_and_pyproject_agree(name: str) -> None:
    assert disagreements(_pyproject(), _lock(name), test=name == "test.txt") == []


def test_the_check_sees_a_missing_package_a_version_out_of_range_and_a_stale_pin() -> None:
    pyproject = _pyproject()
    lock = [p for p in _lock("run.txt") if p.name != "trimesh"]
    numpy = next(p for p in lock if p.name == "numpy")
    lock = [Pin("numpy", Version("1.20"), None, numpy.via) if p is numpy else p for p in lock]
    lock.append(Pin("left-pad", Version("1.0"), None, "via lightlab (pyproject.toml)"))
    found = disagreements(pyproject, lock, test=False)
    assert any(line.startswith("trimesh: in pyproject.toml, not in the lock") for line in found)
    assert any(line.startswith("numpy: locked 1.20, outside") for line in found)
    assert any(line.startswith("left-pad: locked for pyproject.toml") for line in found)


def test_run_takes_its_versions_from_test() -> None:
    test = {(p.name, str(p.marker)): p.version for p in _lock("test.txt")}
    for pin in _lock("run.txt"):
        assert test.get((pin.name, str(pin.marker))) == pin.version, pin


def test_this_environment_is_exactly_the_lock() -> None:
    # scripts/test ran scripts/setup.sh, which installed requirements/test.txt.
    pins = [p for p in _lock("test.txt") if p.applies()]
    installed = {p.name: _installed(p.name) for p in pins}
    assert {n: str(v) for n, v in installed.items()} == {p.name: str(p.version) for p in pins}


def test_the_lock_holds_everything_its_packages_need() -> None:
    """The closure: each locked package's own requirements (on this Python) are
    locked too, so pip never resolves anything on its own."""
    pins = {p.name for p in _lock("test.txt") if p.applies()}
    missing = []
    for name in sorted(pins):
        for text in metadata.requires(name) or []:
            req = Requirement(text)
            if req.marker is not None and not req.marker.evaluate({"extra": ""}):
                continue
            if canonicalize_name(req.name) not in pins:
                missing.append(f"{name} needs {req}")
    assert missing == []


def _installed(name: str) -> Version | None:
    try:
        return Version(metadata.version(name))
    except metadata.PackageNotFoundError:
        return None
