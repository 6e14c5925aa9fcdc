tree: fetch_and_return
description: Fetch a book to the desk, then put it back where it came from.
parameters:
  shelf: {type: str, default: B1, description: shelf id in the library map}
  board: {type: int, default: 1, low: 0, description: board of the shelf (0 = lowest)}
  book: {type: int, default: 2, low: 0, description: book index from the left (among those in view)}
  y_m: {type: float, default: 0.0, unit: m, description: where to stand along the shelf (shelf y)}
root:
  sequence:
    name: Fetch and return
    children:
      - subtree:
          tree: fetch_book
          # the return scans one view from 0.25 m where the base stands: fetch from there too
          with: {shelf: $shelf, board: $board, book: $book, position_m: $y_m, scan_distance_m: 0.25}
      - subtree: {tree: return_book, with: {shelf: $shelf, board: $board, y_m: $y_m}}
