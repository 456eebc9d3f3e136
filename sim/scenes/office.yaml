# office: one 45 x 23 m office floor, 3 m ceiling.
#
# Plan (y up): offices along the south (y 0..6.5) and north (y 16.5..23) outer walls; between
# them a ring corridor (2.5 m wide, centre lines y = 7.75 and 15.25, x = 5.25 and 39.75) around
# two meeting-room blocks, split by a cross corridor at x = 22.5. The route walks the west ring
# first (a 49.5 m loop, closed at ~55 s), then goes through south office 2 (in by one door, out
# by the other), round the east ring, through north office 3 and across meeting room B, and
# comes back to the start heading the way it left (144 m a lap).
#
# Walls are centred on their polylines; doors the route uses are 1.4 m wide so a walker on the
# door's axis keeps 0.7 m to the jambs.
name: office
interior: {min: [0, 0, 0], max: [45, 23, 3]}
base_height_m: 1.3

materials:
  - {name: carpet, reflectivity: 12}
  - {name: ceiling_tile, reflectivity: 70}
  - {name: paint, reflectivity: 80}
  - {name: concrete, reflectivity: 45}
  - {name: wood, reflectivity: 35}
  - {name: metal, reflectivity: 60}

geometry:
  - slab: {min: [-0.5, -0.5], max: [45.5, 23.5], z_m: [-0.2, 0.0], material: carpet}
  - slab: {min: [-0.5, -0.5], max: [45.5, 23.5], z_m: [3.0, 3.2], material: ceiling_tile}

  # Outer wall; windows (sill 0.9 m, head 2.2 m) in the south and north offices.
  - wall:
      points: [[0, 0], [45, 0], [45, 23], [0, 23]]
      closed: true
      thickness_m: 0.3
      height_m: 3.0
      material: concrete
      openings:
        - {segment: 0, at_m: 4.5, width_m: 2.0, bottom_m: 0.9, top_m: 2.2}
        - {segment: 0, at_m: 13.5, width_m: 2.0, bottom_m: 0.9, top_m: 2.2}
        - {segment: 0, at_m: 22.5, width_m: 2.0, bottom_m: 0.9, top_m: 2.2}
        - {segment: 0, at_m: 31.5, width_m: 2.0, bottom_m: 0.9, top_m: 2.2}
        - {segment: 2, at_m: 5.5, width_m: 2.0, bottom_m: 0.9, top_m: 2.2}
        - {segment: 2, at_m: 16.75, width_m: 2.0, bottom_m: 0.9, top_m: 2.2}
        - {segment: 2, at_m: 39.5, width_m: 2.0, bottom_m: 0.9, top_m: 2.2}

  # South corridor wall (offices S1..S5 behind it), doors at x = at_m.
  - wall:
      points: [[0, 6.5], [45, 6.5]]
      thickness_m: 0.15
      height_m: 3.0
      material: paint
      openings:
        - {segment: 0, at_m: 7.5, width_m: 1.4}
        - {segment: 0, at_m: 10.5, width_m: 1.4}
        - {segment: 0, at_m: 16.5, width_m: 1.4}
        - {segment: 0, at_m: 25.5, width_m: 1.0}
        - {segment: 0, at_m: 28.5, width_m: 1.0}
        - {segment: 0, at_m: 39.75, width_m: 1.4}
  # North corridor wall (offices N1..N4 behind it).
  - wall:
      points: [[0, 16.5], [45, 16.5]]
      thickness_m: 0.15
      height_m: 3.0
      material: paint
      openings:
        - {segment: 0, at_m: 8.0, width_m: 1.0}
        - {segment: 0, at_m: 17.0, width_m: 1.0}
        - {segment: 0, at_m: 25.0, width_m: 1.4}
        - {segment: 0, at_m: 31.5, width_m: 1.4}
        - {segment: 0, at_m: 39.75, width_m: 1.0}
  # West and east corridor walls, with a door to the end rooms.
  - wall:
      points: [[4, 6.5], [4, 16.5]]
      thickness_m: 0.15
      height_m: 3.0
      material: paint
      openings: [{segment: 0, at_m: 5.0, width_m: 1.0}]
  - wall:
      points: [[41, 6.5], [41, 16.5]]
      thickness_m: 0.15
      height_m: 3.0
      material: paint
      openings: [{segment: 0, at_m: 5.0, width_m: 1.0}]
  # Office partitions.
  - wall: {points: [[9, 0], [9, 6.5]], thickness_m: 0.15, height_m: 3.0, material: paint}
  - wall: {points: [[18, 0], [18, 6.5]], thickness_m: 0.15, height_m: 3.0, material: paint}
  - wall: {points: [[27, 0], [27, 6.5]], thickness_m: 0.15, height_m: 3.0, material: paint}
  - wall: {points: [[36, 0], [36, 6.5]], thickness_m: 0.15, height_m: 3.0, material: paint}
  - wall: {points: [[11, 16.5], [11, 23]], thickness_m: 0.15, height_m: 3.0, material: paint}
  - wall: {points: [[22.5, 16.5], [22.5, 23]], thickness_m: 0.15, height_m: 3.0, material: paint}
  - wall: {points: [[34, 16.5], [34, 23]], thickness_m: 0.15, height_m: 3.0, material: paint}

  # Meeting-room blocks A (west) and B (east). Segment 0 is the south side (x growing),
  # segment 2 the north side (x falling from the east end).
  - wall:
      points: [[6.5, 9], [21.25, 9], [21.25, 14], [6.5, 14]]
      closed: true
      thickness_m: 0.15
      height_m: 3.0
      material: paint
      openings:
        - {segment: 0, at_m: 7.0, width_m: 1.0}
        - {segment: 2, at_m: 7.0, width_m: 1.0}
  - wall:
      points: [[23.75, 9], [38.5, 9], [38.5, 14], [23.75, 14]]
      closed: true
      thickness_m: 0.15
      height_m: 3.0
      material: paint
      openings:
        - {segment: 0, at_m: 4.25, width_m: 1.4}
        - {segment: 2, at_m: 10.5, width_m: 1.4}

  # Pillars (structural grid) in the offices.
  - cylinder: {centre: [22.5, 3.25], radius_m: 0.3, height_m: 3.0, material: concrete}
  - cylinder: {centre: [31.5, 3.25], radius_m: 0.3, height_m: 3.0, material: concrete}
  - cylinder: {centre: [5.5, 19.75], radius_m: 0.3, height_m: 3.0, material: concrete}
  - cylinder: {centre: [16.75, 19.75], radius_m: 0.3, height_m: 3.0, material: concrete}
  - cylinder: {centre: [26.5, 18.2], radius_m: 0.3, height_m: 3.0, material: concrete}
  - cylinder: {centre: [30.0, 18.2], radius_m: 0.3, height_m: 3.0, material: concrete}

  # Desks (1.6 x 0.8 x 0.75 m) along the outer walls, 0.1 m off them.
  - box: {centre: [2.0, 0.65], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [3, 1], step_m: [2.4, 0]}}
  - box: {centre: [11.0, 0.65], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [3, 1], step_m: [2.5, 0]}}
  - box: {centre: [11.0, 2.6], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [3, 1], step_m: [2.5, 0]}}
  - box: {centre: [20.0, 0.65], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [3, 1], step_m: [2.5, 0]}}
  - box: {centre: [29.0, 0.65], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [3, 1], step_m: [2.5, 0]}}
  - box: {centre: [38.0, 0.65], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [3, 1], step_m: [2.5, 0]}}
  - box: {centre: [2.0, 22.35], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [4, 1], step_m: [2.3, 0]}}
  - box: {centre: [13.0, 22.35], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [4, 1], step_m: [2.3, 0]}}
  - box: {centre: [24.5, 22.35], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [4, 1], step_m: [2.4, 0]}}
  - box: {centre: [36.0, 22.35], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [4, 1], step_m: [2.3, 0]}}
  # A desk island in N3 (the route passes it at y = 19.5).
  - box: {centre: [28.25, 21.0], size_m: [3.2, 0.8, 0.75], yaw_deg: 0, material: wood}
  # Meeting tables.
  - box: {centre: [14.0, 11.5], size_m: [5.0, 1.6, 0.75], material: wood}
  - box: {centre: [33.5, 11.5], size_m: [4.0, 1.4, 0.75], material: wood}
  # Cabinets (0.5 deep, 2 m tall) against partitions and block walls.
  - box: {centre: [9.4, 5.0], size_m: [0.5, 1.0, 2.0], material: metal}
  - box: {centre: [17.6, 1.5], size_m: [0.5, 1.0, 2.0], material: metal, array: {count: [1, 2], step_m: [0, 1.05]}}
  - box: {centre: [26.6, 5.0], size_m: [0.5, 1.0, 2.0], material: metal}
  - box: {centre: [35.6, 5.0], size_m: [0.5, 1.0, 2.0], material: metal}
  - box: {centre: [22.9, 18.5], size_m: [0.5, 1.0, 2.0], material: metal}
  - box: {centre: [33.6, 20.0], size_m: [0.5, 1.0, 1.2], yaw_deg: 0, material: metal}
  - box: {centre: [24.35, 11.5], size_m: [0.5, 2.0, 1.1], material: metal}
  - box: {centre: [1.0, 9.0], size_m: [1.2, 0.6, 1.4], material: metal, array: {count: [1, 3], step_m: [0, 2.5]}}
  # Printer in the east end room, boxes in the west one.
  - box: {centre: [43.5, 11.5], size_m: [1.0, 0.8, 1.1], yaw_deg: 20, material: metal}
  - box: {centre: [2.0, 15.0], size_m: [0.8, 0.6, 0.6], yaw_deg: 35, material: wood}

route:
  cruise_speed_m_s: 1.2
  loop_back_to_start: true
  waypoints:
    - {xy: [20, 7.75], stop_s: 3}   # start (and each lap's end): a stand for the IMU and a capture
    - [5.25, 7.75]
    - {xy: [5.25, 11.5], stop_s: 3}
    - [5.25, 15.25]
    - {xy: [18, 15.25], stop_s: 3}
    - [22.5, 15.25]
    - [22.5, 7.75]         # west loop closes passing the start again (49.5 m)
    - [16.5, 7.75]
    - [16.5, 4.5]          # into office S2 by its east door
    - {xy: [13.5, 4.5], stop_s: 4}
    - [10.5, 4.5]
    - [10.5, 7.75]         # out by its west door
    - {xy: [28, 7.75], stop_s: 3}
    - [39.75, 7.75]
    - {xy: [39.75, 13], stop_s: 4}
    - [39.75, 15.25]
    - [31.5, 15.25]
    - [31.5, 19.5]         # into office N3
    - {xy: [28.25, 19.5], stop_s: 5}
    - [25, 19.5]
    - [25, 15.25]
    - [28, 15.25]
    - {xy: [28, 11.5], stop_s: 4}   # across meeting room B
    - [28, 7.75]

people:
  - {id: walker_south, radius_m: 0.25, height_m: 1.78, speed_m_s: 1.3, path: [[6, 7.3], [38, 7.3]]}
  - {id: walker_north, radius_m: 0.22, height_m: 1.65, speed_m_s: 1.1, start_delay_s: 3, path: [[38, 15.7], [6, 15.7]]}
  - {id: walker_cross, radius_m: 0.24, height_m: 1.82, speed_m_s: 0.9, path: [[22.9, 8.2], [22.9, 14.8]]}
  - {id: walker_s1, radius_m: 0.23, height_m: 1.70, speed_m_s: 1.0, start_delay_s: 8,
     path: [[2.0, 4.0], [7.5, 4.0], [7.5, 7.3], [15, 7.3]]}
