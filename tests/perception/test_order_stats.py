"""The median by partition gives np.median's values exactly."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from bookbot_bt.perception.order_stats import clamp, median


@pytest.mark.parametrize("shape", [(1,), (2,), (7,), (8,), (5, 9), (6, 10)])
@pytest.mark.parametrize("dtype", [np.float64, np.float32, np.int64])
def test_median_matches_numpy(shape: tuple[int, ...], dtype: type) -> None:
    rng = np.random.default_rng(3)
    values: np.ndarray[Any, Any] = (rng.normal(size=shape) * 10).astype(dtype)
    if dtype is not np.int64:
        values.flat[0] = -np.inf
    for axis in [None, *range(len(shape))]:
        for keepdims in (False, True):
            expected = np.median(values, axis=axis, keepdims=keepdims)
            got = median(values, axis=axis, keepdims=keepdims)
            assert np.shape(got) == np.shape(expected)
            assert np.asarray(got).dtype == np.asarray(expected).dtype
            assert np.array_equal(got, expected)


def test_known_medians() -> None:
    assert median([3.0, 1.0, 2.0]) == 2.0
    assert median([4.0, 1.0, 3.0, 2.0]) == 2.5
    assert np.array_equal(median(np.array([[1.0, 9.0], [5.0, 3.0]]), axis=0), [3.0, 6.0])
    with pytest.raises(ValueError):
        median(np.zeros(0))


def test_clamp_matches_numpy_clip() -> None:
    rng = np.random.default_rng(5)
    values = rng.normal(size=50)
    values[3] = np.nan
    lo, hi = rng.normal(size=50) - 1.0, rng.normal(size=50) + 1.0
    assert np.array_equal(clamp(values, lo, hi), np.clip(values, lo, hi), equal_nan=True)
    ints = np.arange(-5, 15)
    got = clamp(ints, 0, 9)
    assert got.dtype == ints.dtype and np.array_equal(got, np.clip(ints, 0, 9))
