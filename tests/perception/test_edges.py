"""The rounded-edge correction and the joining of a spine whose stripe a title broke."""

from __future__ import annotations

import numpy as np

from bookbot_bt.perception import SensorModel
from bookbot_bt.perception.boundaries import fit_face
from bookbot_bt.perception.edges import (
    Edges,
    arc_correction,
    frame_tilt,
    join_unsupported,
    tan_leans,
)
from bookbot_bt.perception.inclination import EdgeFit


def test_the_arc_correction_puts_the_edge_at_the_arcs_end() -> None:
    rng = np.random.default_rng(0)
    radius = 0.003
    phi = rng.uniform(0.0, np.pi / 2, 100)
    delta = radius * (1 - np.cos(phi))  # depth of a stripe end on the arc at angle phi
    beyond = arc_correction(delta, radius)
    assert np.allclose(radius * np.sin(phi) + beyond, radius)  # lands on the true edge
    assert np.all(np.diff(arc_correction(np.linspace(0, radius, 20), radius)) <= 0)


def _edges(support: int, n: int = 2) -> Edges:
    z = np.zeros(n)
    s = np.full(n, support, np.int64)
    return Edges(z, z, z, np.zeros((n, 2)), np.zeros((n, 2)), (), s, s.copy(), z, z, z)


def test_faces_with_no_image_edge_between_them_are_one_spine() -> None:
    y = np.concatenate([np.arange(0.05, 0.02, -0.0005), np.arange(0.012, -0.01, -0.0005)])
    points = np.column_stack([np.full(len(y), 0.25), y, np.zeros(len(y))])
    split = int(np.argmax(y < 0.015))
    faces = [fit_face(points, 0, split), fit_face(points, split, len(y))]
    (joined,) = join_unsupported(points, faces, _edges(support=12))
    assert (joined.start, joined.stop) == (0, len(y))
    assert len(join_unsupported(points, faces, _edges(support=70))) == 2  # real edges
    deeper = points.copy()
    deeper[split:, 0] += 0.004  # a step in depth: two books
    faces = [fit_face(deeper, 0, split), fit_face(deeper, split, len(y))]
    assert len(join_unsupported(deeper, faces, _edges(support=12))) == 2


def test_tan_lean_inverts_the_projection_of_a_tilted_edge(sensor: SensorModel) -> None:
    rng = np.random.default_rng(2)
    for _ in range(50):
        lean, tilt = rng.uniform(-0.45, 0.45), rng.uniform(-0.1, 0.1)
        axis = np.array([tilt, np.tan(lean), 1.0])
        start = np.array([rng.uniform(0.2, 0.3), rng.uniform(-0.1, 0.1), rng.uniform(-0.02, 0)])
        ends = sensor.to_rectified(np.stack([start - 1e-4 * axis, start + 1e-4 * axis]))
        slope = (ends[1, 0] - ends[0, 0]) / (ends[1, 1] - ends[0, 1])  # d col / d row
        got = tan_leans(sensor, np.array([slope]), start[None, :], tilt)[0]
        assert abs(got - np.tan(lean)) < 1e-6
        if abs(start[1] * tilt / start[0]) > 0.005:  # ignoring the tilt is visibly wrong
            assert abs(tan_leans(sensor, np.array([slope]), start[None, :], 0.0)[0] - got) > 0.004


def test_thin_books_edges_give_no_frame_tilt(sensor: SensorModel) -> None:
    """Three upright books 30 mm thick give no tilt; four 6 mm books beside them whose
    right edges' image slopes are off by 0.01 (a pixel over the rows fitted) would
    outvote them with their vanishing points: their edges are too close to say anything."""

    def edge(y: float, slope_error: float = 0.0) -> tuple[float, float, float]:
        p = np.array([[0.25, y, -0.01], [0.25, y, 0.05]])
        (c0, r0), (c1, r1) = sensor.to_rectified(p)
        return float((c1 - c0) / (r1 - r0)) + slope_error, float(c0), float(r0)

    thin = (-0.03, -0.045, -0.06, -0.075)
    lefts = [edge(y) for y in (0.09, 0.05, 0.01, *thin)]
    rights = [edge(y - 0.03) for y in (0.09, 0.05, 0.01)]
    rights += [edge(y - 0.006, 0.01) for y in thin]
    both = lefts + rights
    fits = EdgeFit(
        np.array([e[0] for e in both]),
        np.array([e[1] for e in both]),
        np.full(len(both), 72, np.int64),
        np.full(len(both), 0.3),
    )
    rows = np.array([e[2] for e in both])
    assert frame_tilt(sensor, fits, rows, 7) == 0.0
