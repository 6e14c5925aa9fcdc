"""The robot config and sensor file readers on random and mutated input: a checked model or
their own error (`ConfigError`, `PerceptionError`), nothing else."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from hypothesis import given
from hypothesis import strategies as st

from bookbot_bt.config import DATA_DIR, load_config, parse_config
from bookbot_bt.drivers.validate import validate_devices
from bookbot_bt.errors import BookbotError
from bookbot_bt.perception.sensor_file import load_sensor, parse_sensor
from tests.fuzz.bounds import FUZZ, bounded

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = [
    yaml.safe_load((ROOT / "docs" / name).read_text())
    for name in ("robot-emulator.yaml", "robot-hardware.example.yaml")
]
SENSOR = yaml.safe_load((DATA_DIR / "sensor.yaml").read_text())

scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(2**70), 2**70),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=12),
)
values = st.recursive(
    scalars,
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4)
    ),
    max_leaves=20,
)


@st.composite
def mutated(draw: st.DrawFn, original: Any) -> Any:
    """``original`` with a few of its values replaced, removed or added, anywhere."""
    data = yaml.safe_load(yaml.safe_dump(original))
    for _ in range(draw(st.integers(1, 4))):
        node = data
        while isinstance(node, (dict, list)) and node and draw(st.booleans()):
            key = draw(
                st.sampled_from(
                    sorted(node, key=str) if isinstance(node, dict) else range(len(node))
                )
            )
            child = node[key]
            if not isinstance(child, (dict, list)) or not child:
                break
            node = child
        if isinstance(node, dict) and node:
            key = draw(st.sampled_from(sorted(node, key=str)))
            action = draw(st.sampled_from(("replace", "remove", "add")))
            if action == "replace":
                node[key] = draw(values)
            elif action == "remove":
                del node[key]
            else:
                node[draw(st.text(max_size=8))] = draw(values)
        elif isinstance(node, list) and node:
            node[draw(st.integers(0, len(node) - 1))] = draw(values)
    return data


def check_config(data: Any) -> None:
    config = parse_config(data, source="fuzzed.yaml", base_dir=ROOT / "docs")
    validate_devices(config)


@FUZZ
@given(data=st.sampled_from(CONFIGS).flatmap(mutated))
def test_mutated_configs(data: Any) -> None:
    bounded(lambda: check_config(data), (BookbotError,))


@FUZZ
@given(data=values)
def test_random_config_data(data: Any) -> None:
    bounded(lambda: check_config(data), (BookbotError,))


@FUZZ
@given(data=mutated(SENSOR))
def test_mutated_sensor_files(data: Any) -> None:
    bounded(lambda: parse_sensor(data, source="fuzzed.yaml"), (BookbotError,))


@FUZZ
@given(raw=st.binary(max_size=1500))
def test_random_bytes_as_config_and_sensor_files(tmp_path_factory: Any, raw: bytes) -> None:
    path: Path = tmp_path_factory.mktemp("fuzz") / "fuzzed.yaml"
    path.write_bytes(raw)
    bounded(lambda: load_config(path), (BookbotError,))
    bounded(lambda: load_sensor(path), (BookbotError,))
