tree: fetch_book
description: >-
  Take one book off a shelf (the paper's section 3.2), check that it came out and that it
  is the right one, try again after a recovery if not, then carry it to the desk.
parameters:
  shelf: {type: str, default: B1, description: shelf id in the library map}
  board: {type: int, default: 1, low: 0, description: board of the shelf (0 = lowest)}
  by: {type: str, default: index, choices: [index, position, column], description: how the book is chosen}
  book: {type: int, default: 2, low: 0, description: book index from the left (among those in view)}
  position_m: {type: float, default: 0.0, unit: m, description: "shelf y of the book: the catalogue's (by position), or where the views are (by index, column)"}
  window_m: {type: float, default: 0.15, unit: m, low: 0.0, description: how far off the catalogue's position may be}
  thickness_m: {type: float, default: 0.0, unit: m, low: 0.0, description: "the catalogue's thickness of the book (0 = unknown)"}
  row_m: {type: list, default: [], description: "the catalogue's thicknesses of the books around the target in call-number order, left to right, m (by position; empty = none)"}
  row_index: {type: int, default: 0, low: 0, description: "the target's place in row_m"}
  column_px: {type: float, default: 256.0, description: image column of the book in the middle view (by column)}
  stand_m: {type: float, default: 0.85, unit: m, low: 0.3, description: base centre to the shelf's front edge}
  views: {type: int, default: 1, low: 1, description: "views per scan along the shelf (by index or column: the view a user counts on)"}
  catalogue_views: {type: int, default: 3, low: 1, description: "views of the first scan by a catalogue entry (by position)"}
  catalogue_distance_m: {type: float, default: 0.25, unit: m, low: 0.15, description: "camera to spines in the first scan by a catalogue entry (three views 0.12 m apart from 0.25 m see +-0.25 m, the stripe 1.6 times as bright as from 0.32 m)"}
  wide_views: {type: int, default: 3, low: 1, description: "views of the scan along the shelf when the first finds no book that fits"}
  wide_spacing_m: {type: float, default: 0.15, unit: m, low: 0.01, description: distance between the wide scan's views}
  wide_distance_m: {type: float, default: 0.25, unit: m, low: 0.15, description: "camera to spines in the wide scan (from 0.25 m the stripe is 1.6 times as bright as from 0.32 m: fewer faint spines lost)"}
  spacing_m: {type: float, default: 0.12, unit: m, low: 0.01, description: distance between the views}
  scan_distance_m: {type: float, default: 0.32, unit: m, low: 0.15, description: "camera to spines when scanning (0.32 m sees +-0.17 m: the catalogue's window)"}
  closer_m: {type: float, default: 0.0, unit: m, low: 0.0, description: second look from this distance (0 = none)}
  attempts: {type: int, default: 3, low: 1, description: attempts before giving up}
  verify: {type: bool, default: true, description: check what was taken (false = the paper's sequence unchecked)}
  margin_m: {type: float, default: 0.010, unit: m, low: 0.0, description: opening beyond the thickness (within the gripper's 70 mm)}
  press_widen_m: {type: float, default: 0.0, unit: m, low: 0.0, high: 0.02, description: "after a finger pressed on a book, open this much wider next time (0: re-centre with the usual opening)"}
  tipped_look: {type: bool, default: false, description: "after a failed attempt, look for books that tipped and re-plan (off: it cost caught faults on the paper suite)"}
  speed_mps: {type: float, default: 0.3, unit: m/s, low: 0.01, high: 0.3, description: driving speed}
root:
  sequence:
    name: Fetch book
    children:
      - navigate: {name: Drive to shelf, shelf: $shelf, y_m: $position_m, distance_m: $stand_m, speed_mps: $speed_mps}
      - set: {name: No fall yet, key: /fetch/abort, value: false}
      - set: {name: Usual opening, key: /fetch/widen_m, value: 0.0}
      - set: {name: How the book is chosen, key: /fetch/by, value: $by}
      - retry:
          name: Up to N attempts
          attempts: $attempts
          child:
            selector:
              name: Attempt or recover
              memory: true
              children:
                - sequence:
                    name: One attempt
                    children:
                      - check: {name: No book fell, key: /fetch/abort, equals: false}
                      - selector:
                          name: Find the book
                          memory: true
                          children:
                            # a catalogue entry: closer views on either side, so that the
                            # target's neighbours (the catalogue's row) are seen brightly
                            - sequence:
                                name: Around the catalogue's place
                                children:
                                  - check: {name: By the catalogue, key: /fetch/by, equals: position}
                                  - scan_shelf:
                                      name: Close scan
                                      board: $board
                                      around: true
                                      position_m: $position_m
                                      distance_m: $catalogue_distance_m
                                      views: $catalogue_views
                                      spacing_m: $spacing_m
                                      closer_m: $closer_m
                                      attempt: true
                                  - locate_spine: &locate
                                      name: Locate spine
                                      by: $by
                                      book: $book
                                      position_m: $position_m
                                      tolerance_m: $window_m
                                      thickness_m: $thickness_m
                                      row_m: $row_m
                                      row_index: $row_index
                                      column_px: $column_px
                            # by index or column: the one view a user counts or clicks on
                            - sequence:
                                name: In the catalogue's window
                                children:
                                  - check: {name: Not by the catalogue, key: /fetch/by, not_equals: position}
                                  - scan_shelf:
                                      name: Scan
                                      board: $board
                                      around: true
                                      position_m: $position_m
                                      distance_m: $scan_distance_m
                                      views: $views
                                      spacing_m: $spacing_m
                                      closer_m: $closer_m
                                      attempt: true
                                  - locate_spine: *locate
                            # not found there: views along the shelf on both sides, so the
                            # target's neighbours (the catalogue's row) come into view too
                            - sequence:
                                name: Along the shelf
                                children:
                                  - scan_shelf:
                                      name: Wide scan
                                      board: $board
                                      around: true
                                      position_m: $position_m
                                      distance_m: $wide_distance_m
                                      views: $wide_views
                                      spacing_m: $wide_spacing_m
                                  - locate_spine: *locate
                      - close_look: {name: Look again}
                      - align_hand: {name: Align hand, margin_m: $margin_m}
                      - open_gripper: {name: Open gripper, margin_m: $margin_m}
                      - swing_down: {name: Swing down}
                      - grasp: {name: Grasp}
                      - extract: {name: Extract}
                      - timeout:
                          seconds: 20
                          child: {verify_taken: {name: Verify taken, check: $verify}}
                # After a failed attempt, the recovery its cause asks for (/fetch/cause, named
                # by the skill that noticed; docs/skills.md, Recovery by cause), each a tree of
                # its own (trees/recover_*.yaml); then, unless the run stops, a look for a book
                # that tipped over, which makes the next attempt re-plan from a fresh scan.
                - sequence:
                    name: Recover
                    children:
                      - selector:
                          name: By cause
                          memory: true
                          children:
                            - sequence:
                                name: A book fell
                                children:
                                  - check: {name: Cause is a drop, key: /fetch/cause, equals: dropped}
                                  - subtree: {tree: recover_stop_after_drop}
                            - sequence:
                                name: Finger on a spine
                                children:
                                  - check: {name: Cause is a stall, key: /fetch/cause, equals: stall}
                                  - subtree: {tree: recover_recentre_after_press, with: {widen_m: $press_widen_m}}
                            - sequence:
                                name: Wrong book held
                                children:
                                  - check: {name: Cause is another book, key: /fetch/cause, in: [wrong_width, still_there]}
                                  - subtree: {tree: recover_put_back_wrong_book}
                            - subtree: {tree: recover_rescan_after_push, name: "Missed, pushed or lost"}
                      - subtree: {tree: recover_replan_after_tipped, with: {look: $tipped_look}}
                      - failure: {name: Attempt failed}
      - subtree: {tree: carry_to_desk, with: {speed_mps: $speed_mps}}
      - still_holding: {name: Book still held}
