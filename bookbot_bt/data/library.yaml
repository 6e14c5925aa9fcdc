# The default library (docs/simulation.md describes the format). World frame: metres on the
# floor plan. Two aisles along x joined by cross aisles at both ends; shelves A1-A3 north of
# the first aisle, B1-B3 south of it, C1-C2 south of the second. Boards lie within the
# hand's reach (0.4 to 1.1 m, the paper's envelope) and 0.38 m or more apart, so that above
# an A4 book (297 mm) there is room for the gripper to swing down.
# A shelf's pose is the middle of its boards' front edge and the direction into the shelf.
name: default
home: {x_m: 0.3, y_m: 0.0, yaw_deg: 0.0}     # the desk where fetched books are brought
poses:
  charger: {x_m: 0.3, y_m: -2.8, yaw_deg: 180.0}
stand_distance_m: 0.55                        # base centre to shelf front when scanning
board_thickness_m: 0.02
shelves:
  - {id: A1, pose: {x_m: 1.5, y_m: 1.2, yaw_deg: 90}, length_m: 0.9, depth_m: 0.30,
     height_m: 1.25, boards_m: [0.40, 0.80], node: a1}
  - {id: A2, pose: {x_m: 2.5, y_m: 1.2, yaw_deg: 90}, length_m: 0.9, depth_m: 0.30,
     height_m: 1.25, boards_m: [0.40, 0.80], node: a2}
  - {id: A3, pose: {x_m: 3.5, y_m: 1.2, yaw_deg: 90}, length_m: 0.9, depth_m: 0.30,
     height_m: 1.25, boards_m: [0.40, 0.80], node: a3}
  - {id: B1, pose: {x_m: 1.5, y_m: -1.2, yaw_deg: -90}, length_m: 0.9, depth_m: 0.30,
     height_m: 1.55, boards_m: [0.70, 1.10], node: a1}
  - {id: B2, pose: {x_m: 2.5, y_m: -1.2, yaw_deg: -90}, length_m: 0.9, depth_m: 0.30,
     height_m: 1.55, boards_m: [0.70, 1.10], node: a2}
  - id: B3
    pose: {x_m: 3.5, y_m: -1.2, yaw_deg: -90}
    length_m: 0.9
    depth_m: 0.30
    height_m: 1.55
    boards_m: [0.70, 1.10]
    node: a3
    books:                                    # board 0 is listed; the others are generated
      0:
        - {thickness_mm: 32, height_mm: 240, depth_mm: 170, mass_g: 320, gap_mm: 40, title: Atlas}
        - {thickness_mm: 18, height_mm: 210, depth_mm: 148, mass_g: 150, gap_mm: 0}
        - {thickness_mm: 25, height_mm: 297, depth_mm: 210, mass_g: 390, gap_mm: 3}
        - {thickness_mm: 14, height_mm: 230, depth_mm: 160, mass_g: 140, lean_deg: 12}
        - {thickness_mm: 40, height_mm: 260, depth_mm: 185, mass_g: 380, gap_mm: 0, spine_x_mm: -6}
        - {thickness_mm: 22, height_mm: 250, depth_mm: 175, mass_g: 230, gap_mm: 12}
        - {thickness_mm: 30, height_mm: 280, depth_mm: 200, mass_g: 360, gap_mm: 1, spine_x_mm: 4}
        - {thickness_mm: 12, height_mm: 215, depth_mm: 150, mass_g: 120, gap_mm: 25}
        - {thickness_mm: 45, height_mm: 297, depth_mm: 210, mass_g: 400, gap_mm: 2}
        - {thickness_mm: 20, height_mm: 220, depth_mm: 155, mass_g: 180, gap_mm: 0, lean_deg: -10}
        - {thickness_mm: 28, height_mm: 265, depth_mm: 190, mass_g: 300, gap_mm: 0}
  - {id: C1, pose: {x_m: 1.5, y_m: -3.6, yaw_deg: -90}, length_m: 0.9, depth_m: 0.30,
     height_m: 1.40, boards_m: [0.55, 0.95], node: c1}
  - {id: C2, pose: {x_m: 2.5, y_m: -3.6, yaw_deg: -90}, length_m: 0.9, depth_m: 0.30,
     height_m: 1.40, boards_m: [0.55, 0.95], node: c2}
route:
  nodes:
    desk: [0.3, 0.0]
    a1: [1.5, 0.0]
    a2: [2.5, 0.0]
    a3: [3.5, 0.0]
    east1: [4.7, 0.0]
    east2: [4.7, -2.8]
    c3: [3.5, -2.8]
    c2: [2.5, -2.8]
    c1: [1.5, -2.8]
    west2: [0.3, -2.8]
  edges:
    - [desk, a1]
    - [a1, a2]
    - [a2, a3]
    - [a3, east1]
    - [east1, east2]
    - [east2, c3]
    - [c3, c2]
    - [c2, c1]
    - [c1, west2]
    - [west2, desk]
