# twin_rooms: two identical rooms side by side off one corridor, 26 x 14 x 3 m: a place where a
# submap in one room looks exactly like a submap in the other, so a place-recognition front end
# proposes the wrong room and GICP registers it beautifully. Only the odometry (the rooms are 13 m
# apart) and the other loops can tell (core/loop/README.md).
#
# Plan (y up): a 3 m corridor along the south (y 0..3), the rooms A (x 0..13) and B (x 13..26) north
# of it (y 3..14). Every wall is 0.15 m thick, so room B is room A moved by exactly 13 m in x: the
# same door, windows, table, cabinets, shelf, pillar and desk at the same place in each room. Only
# the corridor's two end walls and what shows through the doors differ. The route walks into room A,
# round its table, back out, along the corridor into room B, round its table, and back to the start:
# ~90 m a lap, so a 180 s walk revisits both rooms.
name: twin_rooms
interior: {min: [0, 0, 0], max: [26, 14, 3]}
base_height_m: 1.3

materials:
  - {name: carpet, reflectivity: 12}
  - {name: ceiling_tile, reflectivity: 70}
  - {name: paint, reflectivity: 80}
  - {name: concrete, reflectivity: 45}
  - {name: wood, reflectivity: 35}
  - {name: metal, reflectivity: 60}

geometry:
  - slab: {min: [-0.5, -0.5], max: [26.5, 14.5], z_m: [-0.2, 0.0], material: carpet}
  - slab: {min: [-0.5, -0.5], max: [26.5, 14.5], z_m: [3.0, 3.2], material: ceiling_tile}

  # Outer wall; segment 2 is the north side, x falling from 26: windows at x 22 and 17 (room B) and
  # at x 9 and 4 (room A), the same places in each room.
  - wall:
      points: [[0, 0], [26, 0], [26, 14], [0, 14]]
      closed: true
      thickness_m: 0.15
      height_m: 3.0
      material: concrete
      openings:
        - {segment: 2, at_m: 4.0, width_m: 2.0, bottom_m: 0.9, top_m: 2.2}
        - {segment: 2, at_m: 9.0, width_m: 2.0, bottom_m: 0.9, top_m: 2.2}
        - {segment: 2, at_m: 17.0, width_m: 2.0, bottom_m: 0.9, top_m: 2.2}
        - {segment: 2, at_m: 22.0, width_m: 2.0, bottom_m: 0.9, top_m: 2.2}
  # The corridor wall, a 2.4 m door into each room at x 6.5 and 19.5.
  - wall:
      points: [[0, 3], [26, 3]]
      thickness_m: 0.15
      height_m: 3.0
      material: paint
      openings:
        - {segment: 0, at_m: 6.5, width_m: 2.4, top_m: 2.2}
        - {segment: 0, at_m: 19.5, width_m: 2.4, top_m: 2.2}
  # The partition between the rooms.
  - wall: {points: [[13, 3], [13, 14]], thickness_m: 0.15, height_m: 3.0, material: paint}

  # Furniture, each item once per room (array step 13 m in x).
  - box: {centre: [6.5, 8.5], size_m: [3.0, 1.4, 0.75], material: wood, array: {count: [2, 1], step_m: [13, 0]}}
  - box: {centre: [2.0, 13.55], size_m: [1.2, 0.5, 2.0], material: metal, array: {count: [2, 1], step_m: [13, 0]}}
  - box: {centre: [3.4, 13.55], size_m: [1.2, 0.5, 2.0], material: metal, array: {count: [2, 1], step_m: [13, 0]}}
  - box: {centre: [12.6, 8.5], size_m: [0.4, 2.0, 1.8], material: wood, array: {count: [2, 1], step_m: [13, 0]}}
  - box: {centre: [10.5, 13.0], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [2, 1], step_m: [13, 0]}}
  - box: {centre: [1.0, 4.2], size_m: [1.4, 0.7, 1.1], material: metal, array: {count: [2, 1], step_m: [13, 0]}}
  - cylinder: {centre: [1.2, 8.5], radius_m: 0.25, height_m: 3.0, material: concrete, array: {count: [2, 1], step_m: [13, 0]}}

route:
  cruise_speed_m_s: 1.2
  loop_back_to_start: true
  waypoints:
    - {xy: [3.0, 0.9], stop_s: 2}   # start: a short stand in the corridor, facing east
    # Room A: in through the door's west half, round the table, out through its east half.
    - [6.0, 0.9]
    - [6.0, 4.8]
    - [3.5, 6.5]
    - [3.5, 11.5]
    - [9.5, 11.5]
    - [9.5, 6.5]
    - [7.0, 4.8]
    - [7.0, 1.5]
    # Room B: the same walk 13 m east.
    - [19.0, 1.5]
    - [19.0, 4.8]
    - [16.5, 6.5]
    - [16.5, 11.5]
    - [22.5, 11.5]
    - [22.5, 6.5]
    - [20.0, 4.8]
    - {xy: [20.0, 2.1], stop_s: 2}  # a capture
    # Back west along the corridor's north half and round at its west end.
    - [2.2, 2.1]
    - [1.3, 1.5]

people:
  - {id: walker_corridor, radius_m: 0.24, height_m: 1.75, speed_m_s: 1.1, start_delay_s: 20, path: [[12, 0.7], [25, 0.7]]}
