"""The wheel (not only the editable checkout) carries the trees and finds them."""

from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_wheel_ships_packages_and_trees(tmp_path: Path) -> None:
    dist = tmp_path / "dist"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "build",
            "--wheel",
            "--no-isolation",
            "--outdir",
            str(dist),
            str(ROOT),
        ],
        check=True,
        capture_output=True,
        timeout=300,
    )
    (wheel,) = dist.glob("bookbot_bt-*.whl")
    with zipfile.ZipFile(wheel) as archive:
        names = set(archive.namelist())
        archive.extractall(tmp_path / "site")
    shipped = sorted(p.name for p in (ROOT / "trees").glob("*.yaml"))
    assert shipped and all(f"bookbot_bt/trees/{name}" in names for name in shipped)
    # One top-level import package, so that the wheel collides with no other distribution
    # (a top-level `skills` or `drivers` would); everything else is metadata.
    top_level = {
        name.split("/")[0] for name in names if not name.split("/")[0].endswith(".dist-info")
    }
    assert top_level == {"bookbot_bt"}
    for package in ("bookbot_bt", "bookbot_bt/skills", "bookbot_bt/drivers"):
        assert f"{package}/__init__.py" in names and f"{package}/py.typed" in names
    assert "bookbot_bt/data/robot.yaml" in names
    entry_points = next(n for n in names if n.endswith("entry_points.txt"))
    assert "bookbot = bookbot_bt.cli:main" in zipfile.ZipFile(wheel).read(entry_points).decode()
    probe = (
        "import bookbot_bt\n"
        "from bookbot_bt.loader import load_tree, project_trees_dir\n"
        "print(bookbot_bt.__file__)\n"
        "print(project_trees_dir())\n"
        "print(load_tree('demo').name)\n"
        "import bookbot_bt.skills, bookbot_bt.drivers\n"
    )
    env = {**os.environ, "PYTHONPATH": str(tmp_path / "site")}
    env.pop("BOOKBOT_TREES", None)
    result = subprocess.run(
        [sys.executable, "-c", probe],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    )
    module_file, trees_dir, loaded = result.stdout.split()
    site = str(tmp_path / "site")
    assert module_file.startswith(site) and trees_dir == f"{site}/bookbot_bt/trees"
    assert loaded == "demo"
