tree: scan_shelf
description: Survey a whole shelf board and leave the merged book list on the blackboard.
parameters:
  shelf: {type: str, default: B1, description: shelf id in the library map}
  board: {type: int, default: 1, low: 0, description: board of the shelf (0 = lowest)}
  stand_m: {type: float, default: 0.85, unit: m, low: 0.3, description: base centre to the shelf's front edge}
  views: {type: int, default: 3, low: 1, description: views along the shelf}
  spacing_m: {type: float, default: 0.12, unit: m, low: 0.02, description: distance between views}
root:
  sequence:
    name: Survey shelf
    children:
      - navigate: {name: Drive to shelf, shelf: $shelf, distance_m: $stand_m}
      - scan_shelf: {name: Scan, board: $board, views: $views, spacing_m: $spacing_m}
      - go_home: {name: Tuck arm}
