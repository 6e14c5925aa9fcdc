"""A held book meeting the shelf: it slips in the fingers instead of passing through.

The geometric world carries a held book rigidly with the hand. When the hand's motion
would press it into the shelf itself (its own board, the board above, a side panel or
the back wall: the carry pose's wrist turn, the return's insert swing), the board pushes
back with whatever the arm's servos push (tens of newtons), far more than the pads'
friction holds (``2 friction force``, 12 N at 10 N and 0.6): the book slips in the grip,
as MuJoCo's does, and stays out of the wood. `push_out` gives the shift (shelf frame)
that takes a book's box out of the structure of its board's bay; the holding applies it
and remembers the book's new place between the pads.
"""

from __future__ import annotations

import numpy as np

from bookbot_bt.drivers.sim.books import SimBook
from bookbot_bt.drivers.sim.geometry import FloatArray
from bookbot_bt.library import Shelf

#: Points of the book's box checked (per axis, corners and middles: 27 points).
_GRID = np.array([0.0, 0.5, 1.0])
#: Penetrations below this are the soft contact of a resting book, m.
TOLERANCE_M = 0.002
#: The side panels' thickness, m (the physics world's, `physics.materials.PANEL_M`).
PANEL_M = 0.018


def box_points(book: SimBook, T_shelf_book: FloatArray) -> FloatArray:
    """27 points of the book's box (corners, edge and face middles, centre), shelf frame."""
    size = np.array([book.depth_m, book.thickness_m, book.height_m])
    low = np.array([0.0, -book.thickness_m / 2, 0.0])
    grid = np.array([[x, y, z] for x in _GRID for y in _GRID for z in _GRID]) * size + low
    out: FloatArray = grid @ T_shelf_book[:3, :3].T + T_shelf_book[:3, 3]
    return out


def push_out(book: SimBook, T_shelf_book: FloatArray, shelf: Shelf, board: int) -> FloatArray:
    """The shift (shelf frame, m) that takes the book out of its bay's wood (0: clear)."""
    p = box_points(book, T_shelf_book)
    half = shelf.length_m / 2
    ceiling = shelf.board(board).clearance_m
    shift = np.zeros(3)
    inside = (p[:, 0] > TOLERANCE_M) & (np.abs(p[:, 1]) < half)
    if np.any(inside):
        low = float(p[inside, 2].min())
        high = float(p[inside, 2].max())
        if low < -TOLERANCE_M:
            shift[2] = -low  # into its own board: up
        elif high > ceiling + TOLERANCE_M and low < ceiling:
            shift[2] = ceiling - high  # into the board above: down
        deep = float(p[inside, 0].max())
        if deep > shelf.depth_m + TOLERANCE_M:
            shift[0] = shelf.depth_m - deep  # into the back wall
    beside = (p[:, 0] > TOLERANCE_M) & (p[:, 2] < ceiling) & (p[:, 2] > 0.0)
    for side in (1.0, -1.0):
        into = beside & (side * p[:, 1] > half + TOLERANCE_M) & (side * p[:, 1] < half + PANEL_M)
        if np.any(into):
            shift[1] = -side * (float(np.max(side * p[into, 1])) - half)  # off the panel
    return shift
