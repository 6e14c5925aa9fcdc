"""Skills from other packages: a real distribution, installed, registers `battery`.

The example package (tests/plugins/example_battery) is built and installed with pip into a
temporary directory (offline: no index, no build isolation, hatchling from this venv) that
the `bookbot` processes below get on their path; its dist-info carries the entry point.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections.abc import Iterator
from importlib import metadata
from pathlib import Path

import pytest

from bookbot_bt.registry import ENTRY_POINT_GROUP, RegistryError, load_registry

PACKAGE = Path(__file__).resolve().parent / "example_battery"


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    target = tmp_path_factory.mktemp("plugin_site")
    command = [sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--no-index"]
    command += ["--no-build-isolation", "--target", str(target), str(PACKAGE)]
    done = subprocess.run(command, capture_output=True, text=True, timeout=300, check=False)
    assert done.returncode == 0, done.stderr
    return target


def bookbot(site: Path, *args: str) -> subprocess.CompletedProcess[str]:
    path = os.pathsep.join(p for p in (str(site), os.environ.get("PYTHONPATH", "")) if p)
    return subprocess.run(
        [sys.executable, "-m", "bookbot_bt.cli", *args],
        env={**os.environ, "PYTHONPATH": path},
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )


@pytest.fixture
def fresh_registry() -> Iterator[None]:
    load_registry.cache_clear()
    yield
    load_registry.cache_clear()


def test_the_installed_package_declares_the_entry_point(site: Path) -> None:
    (dist_info,) = site.glob("bookbot_battery-*.dist-info")
    entry_points = (dist_info / "entry_points.txt").read_text()
    assert f"[{ENTRY_POINT_GROUP}]" in entry_points
    assert "battery = bookbot_battery.battery:Battery" in entry_points


def test_skills_schema_validate_and_run_see_the_plugin(site: Path) -> None:
    listing = bookbot(site, "skills")
    assert listing.returncode == 0 and "battery" in listing.stdout, listing.stderr
    schema = json.loads(bookbot(site, "schema").stdout)
    kinds = [next(iter(kind["properties"])) for kind in schema["$defs"]["node"]["oneOf"]]
    assert "battery" in kinds
    tree = str(PACKAGE / "charged.yaml")
    checked = bookbot(site, "validate", "--strict", tree)
    assert checked.returncode == 0, checked.stderr
    run = bookbot(site, "run", tree, "--json")
    assert run.returncode == 0, run.stderr
    result = json.loads(run.stdout)
    assert result["result"] == "SUCCESS" and result["summary"] == "battery checked"
    without = bookbot(site.parent, "validate", tree)  # not installed: an unknown skill
    assert without.returncode == 2 and "unknown node kind or skill 'battery'" in without.stderr


def test_the_plugins_declared_types_type_checks(site: Path, tmp_path: Path) -> None:
    tree = tmp_path / "typed.yaml"
    tree.write_text(
        "tree: typed\nroot:\n  sequence:\n"
        "    - set: {key: /battery/level, value: 0.9}\n"
        "    - battery: {}\n"
        "    - check: {key: /battery/ok, equals: 1}\n"
    )
    checked = bookbot(site, "validate", str(tree))
    assert checked.returncode == 2
    assert f"{tree}:6:7: check `equals: 1` compares a number with /battery/ok" in checked.stderr


def test_in_process_discovery(
    site: Path, monkeypatch: pytest.MonkeyPatch, fresh_registry: None
) -> None:
    monkeypatch.syspath_prepend(str(site))
    registry = load_registry()
    assert registry.skill_class("battery").__module__ == "bookbot_battery.battery"
    assert "grasp" in registry and "check" in registry  # the package's own skills stay


def test_a_broken_entry_point_names_itself(
    monkeypatch: pytest.MonkeyPatch, fresh_registry: None
) -> None:
    def points(value: str, name: str = "beeper") -> list[metadata.EntryPoint]:
        return [metadata.EntryPoint(name=name, value=value, group=ENTRY_POINT_GROUP)]

    cases = [
        ("tests.api.test_api:Beep", "must be named after its skill, 'beep'"),
        ("tests.api.test_api:Nothing", "cannot load: AttributeError"),
        ("no_such_module_xyz:Thing", "cannot load: ModuleNotFoundError"),
        ("tests.api.test_api:WAIT_THEN_RUN", "expected a subclass of bookbot_bt.skills.Skill"),
    ]
    for value, message in cases:
        monkeypatch.setattr(metadata, "entry_points", lambda group, v=value: points(v))
        load_registry.cache_clear()
        with pytest.raises(RegistryError, match=message) as caught:
            load_registry()
        assert f"entry point beeper = {value!r}" in str(caught.value)
    monkeypatch.setattr(
        metadata, "entry_points", lambda group: points("tests.api.test_api:Beep", "beep")
    )
    load_registry.cache_clear()
    assert "beep" in load_registry()


def test_the_docs_show_the_example_as_it_is() -> None:
    doc = (Path(__file__).resolve().parents[2] / "docs" / "skills.md").read_text()
    code = (PACKAGE / "src" / "bookbot_battery" / "battery.py").read_text()
    assert f"```python\n{code}```" in doc
    assert 'battery = "bookbot_battery.battery:Battery"' in doc
    tree = (PACKAGE / "charged.yaml").read_text().splitlines()
    assert all(line in doc for line in tree if line.startswith("    - "))
