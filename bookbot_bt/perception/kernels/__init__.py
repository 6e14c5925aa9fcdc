"""Compiled inner loops of the perception pipeline (numba, ``@njit(cache=True)``).

Each kernel does, value by value, what the numpy form it replaces did (the same
operations on each value, in the same order; numpy's pairwise summation where numpy
summed), so every result is the same bit for bit: ``tests/perception/test_speed_*.py``
hold each kernel to the direct numpy form. The kernels take float32 / float64 / integer
arrays and return arrays; no Python object crosses into them. They are compiled on their
first call and cached beside their module (``__pycache__``), so later processes load them.

Numba's cache is keyed by the kernel's own source file only, so each kernel module is
self-contained (its small helpers, such as the pairwise sum, live in the same file): a
change to a helper then always recompiles the kernels that use it.
"""
