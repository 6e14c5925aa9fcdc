"""The strict scoring counts what the lenient rules forgive: merged and split books."""

from __future__ import annotations

from bookbot_bt.perception.evaluate import Score, match_one_to_one
from bookbot_bt.perception.pose import BookPose
from bookbot_bt.perception.render.truth import BookTruth


def truth(index: int, left_m: float, right_m: float) -> BookTruth:
    return BookTruth(
        index=index,
        y_left=left_m,
        y_right=right_m,
        spine_x=0.3,
        lean=0.0,
        thickness=left_m - right_m,
        col_left=0.0,
        col_right=10.0,
        row=200.0,
        left_visible=True,
        right_visible=True,
        partial=False,
    )


def pose(left_m: float, right_m: float) -> BookPose:
    return BookPose(
        y_left=left_m, y_right=right_m, spine_x=0.3, lean=0.0, thickness=left_m - right_m
    )


# three books side by side, 30 mm each: [0.06, 0.03], [0.03, 0.0], [0.0, -0.03]
ROW = [truth(0, 0.06, 0.03), truth(1, 0.03, 0.0), truth(2, 0.0, -0.03)]


def test_every_book_found_once_is_perfect_on_both_scores() -> None:
    score = Score()
    score.add([pose(0.0601, 0.0301), pose(0.0299, 0.0001), pose(0.0, -0.0302)], ROW)
    s = score.summary()
    assert s["recall"] == s["strict_recall"] == 1.0
    assert s["precision"] == s["strict_precision"] == 1.0
    assert s["merged"] == s["split"] == 0


def test_a_merge_is_found_twice_leniently_but_once_strictly() -> None:
    score = Score()
    score.add([pose(0.06, 0.0), pose(0.0, -0.03)], ROW)  # books 0 and 1 seen as one
    s = score.summary()
    assert s["recall"] == 1.0  # the lenient rule: the merged book covers both
    # two equal books merged overlap each by half their union: neither is matched
    assert s["strict_recall"] == 1 / 3 and s["strict_precision"] == 1 / 2
    assert s["merged"] == 2 and s["split"] == 0


def test_a_split_is_no_phantom_leniently_but_costs_strict_precision() -> None:
    score = Score()
    score.add([pose(0.06, 0.045), pose(0.045, 0.03), pose(0.03, 0.0), pose(0.0, -0.03)], ROW)
    s = score.summary()
    assert s["precision"] == 1.0  # each piece lies inside a true book
    assert s["strict_recall"] == 2 / 3  # neither half overlaps book 0 by more than half
    assert s["strict_precision"] == 2 / 4
    assert s["split"] == 1 and s["merged"] == 0


def test_one_to_one_matching_takes_the_best_overlap_first() -> None:
    located = [(0.06, 0.0), (0.061, 0.031)]
    true = [(0.06, 0.03)]
    assert match_one_to_one(located, true) == [(1, 0)]
    assert match_one_to_one([(0.06, 0.04)], true) == [(0, 0)]  # IoU 2/3
    assert match_one_to_one([(0.06, 0.046)], true) == []  # IoU 0.47
