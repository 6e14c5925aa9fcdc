tree: return_book
description: >-
  Put the held book back where it was taken from (/target/book, left by fetch_book):
  drive to its shelf, scan the gap, insert it with joint 6, let go and back away.
parameters:
  shelf: {type: str, default: B1, description: shelf id in the library map}
  board: {type: int, default: 1, low: 0, description: board of the shelf (0 = lowest)}
  stand_m: {type: float, default: 0.85, unit: m, low: 0.3, description: base centre to the shelf's front edge}
  y_m: {type: float, default: 0.0, unit: m, description: where to stand along the shelf (shelf y)}
  views: {type: int, default: 1, low: 1, description: views of the scan that finds the gap}
root:
  sequence:
    name: Return book
    children:
      - go_home: {name: Carry pose, pose: carry}
      - navigate: {name: Drive to shelf, shelf: $shelf, y_m: $y_m, distance_m: $stand_m}
      - scan_shelf: {name: Find the gap, board: $board, views: $views}
      - return_book: {name: Insert book}
      - go_home: {name: Tuck arm}
