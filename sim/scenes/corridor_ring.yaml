# corridor_ring: an office floor of 36 x 18 m under a 3 m ceiling whose walk is one lap of a 3 m wide
# corridor ring (centre line 27 x 9 m, 72 m a lap) round a block of meeting rooms.
#
# Plan (y up): offices along the south (y 0..3) and north (y 15..18) outer walls, each with a door
# onto the corridor (two of them closed); the corridor's short ends open into open-plan areas
# (x 0..6 and 30..36) with desk rows, so along the long straights only door frames, the far
# open-plan furniture and the end walls say how far the operator has walked. The route starts with a
# 2 s stand (too short for a stand-time calibration) and stops once, mid-lap, for a capture.
#
# What the scene is for: a corridor ring is where lidar odometry under-measures travel (the long
# axis is weakly observed); docs/odometry.md "Corridor rings" has the figures.
name: corridor_ring
interior: {min: [0, 0, 0], max: [36, 18, 3]}
base_height_m: 1.3

materials:
  - {name: carpet, reflectivity: 12}
  - {name: ceiling_tile, reflectivity: 70}
  - {name: paint, reflectivity: 80}
  - {name: concrete, reflectivity: 45}
  - {name: wood, reflectivity: 35}
  - {name: metal, reflectivity: 60}
  - {name: door, reflectivity: 30}

geometry:
  - slab: {min: [-0.5, -0.5], max: [36.5, 18.5], z_m: [-0.2, 0.0], material: carpet}
  - slab: {min: [-0.5, -0.5], max: [36.5, 18.5], z_m: [3.0, 3.2], material: ceiling_tile}

  # Outer wall, windows in the offices and the open-plan areas.
  - wall:
      points: [[0, 0], [36, 0], [36, 18], [0, 18]]
      closed: true
      thickness_m: 0.3
      height_m: 3.0
      material: concrete
      openings:
        - {segment: 0, at_m: 3.0, width_m: 2.0, bottom_m: 0.9, top_m: 2.2}
        - {segment: 0, at_m: 12.0, width_m: 2.0, bottom_m: 0.9, top_m: 2.2}
        - {segment: 0, at_m: 24.0, width_m: 2.0, bottom_m: 0.9, top_m: 2.2}
        - {segment: 1, at_m: 9.0, width_m: 3.0, bottom_m: 0.9, top_m: 2.2}
        - {segment: 2, at_m: 14.0, width_m: 2.0, bottom_m: 0.9, top_m: 2.2}
        - {segment: 3, at_m: 5.0, width_m: 3.0, bottom_m: 0.9, top_m: 2.2}

  # South corridor wall (offices S1..S5 behind it); S2 and S4 have closed doors (no opening).
  - wall:
      points: [[6, 3], [30, 3]]
      thickness_m: 0.15
      height_m: 3.0
      material: paint
      openings:
        - {segment: 0, at_m: 2.4, width_m: 1.0}
        - {segment: 0, at_m: 12.0, width_m: 1.0}
        - {segment: 0, at_m: 21.6, width_m: 1.0}
  # Closed doors: a leaf 2 cm proud of the wall, the frame's only trace.
  - box: {centre: [13.2, 3.085], size_m: [0.9, 0.02, 2.05], material: door}
  - box: {centre: [22.8, 3.085], size_m: [0.9, 0.02, 2.05], material: door}
  # North corridor wall (offices N1..N5), doors into N1, N3, N4.
  - wall:
      points: [[6, 15], [30, 15]]
      thickness_m: 0.15
      height_m: 3.0
      material: paint
      openings:
        - {segment: 0, at_m: 2.4, width_m: 1.0}
        - {segment: 0, at_m: 12.0, width_m: 1.0}
        - {segment: 0, at_m: 16.8, width_m: 1.0}
  - box: {centre: [13.2, 14.915], size_m: [0.9, 0.02, 2.05], material: door}
  - box: {centre: [27.6, 14.915], size_m: [0.9, 0.02, 2.05], material: door}
  # Office partitions, and the walls closing the office strips towards the open-plan areas.
  - wall: {points: [[6, 0], [6, 3]], thickness_m: 0.15, height_m: 3.0, material: paint}
  - wall: {points: [[30, 0], [30, 3]], thickness_m: 0.15, height_m: 3.0, material: paint}
  - wall: {points: [[6, 15], [6, 18]], thickness_m: 0.15, height_m: 3.0, material: paint}
  - wall: {points: [[30, 15], [30, 18]], thickness_m: 0.15, height_m: 3.0, material: paint}
  - wall: {points: [[10.8, 0], [10.8, 3]], thickness_m: 0.15, height_m: 3.0, material: paint}
  - wall: {points: [[15.6, 0], [15.6, 3]], thickness_m: 0.15, height_m: 3.0, material: paint}
  - wall: {points: [[20.4, 0], [20.4, 3]], thickness_m: 0.15, height_m: 3.0, material: paint}
  - wall: {points: [[25.2, 0], [25.2, 3]], thickness_m: 0.15, height_m: 3.0, material: paint}
  - wall: {points: [[10.8, 15], [10.8, 18]], thickness_m: 0.15, height_m: 3.0, material: paint}
  - wall: {points: [[15.6, 15], [15.6, 18]], thickness_m: 0.15, height_m: 3.0, material: paint}
  - wall: {points: [[20.4, 15], [20.4, 18]], thickness_m: 0.15, height_m: 3.0, material: paint}
  - wall: {points: [[25.2, 15], [25.2, 18]], thickness_m: 0.15, height_m: 3.0, material: paint}

  # The meeting-room block inside the ring (segment 0 = south side, x growing; segment 2 = north
  # side, x falling from the east end), split into three rooms.
  - wall:
      points: [[6, 6], [30, 6], [30, 12], [6, 12]]
      closed: true
      thickness_m: 0.15
      height_m: 3.0
      material: paint
      openings:
        - {segment: 0, at_m: 6.0, width_m: 1.2}
        - {segment: 0, at_m: 18.0, width_m: 1.2}
        - {segment: 2, at_m: 12.0, width_m: 1.2}
  - wall: {points: [[14, 6], [14, 12]], thickness_m: 0.15, height_m: 3.0, material: paint}
  - wall: {points: [[22, 6], [22, 12]], thickness_m: 0.15, height_m: 3.0, material: paint}

  # Furniture: desks in the offices, meeting tables, cabinets, and desk rows in the open-plan ends.
  - box: {centre: [8.4, 0.55], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [5, 1], step_m: [4.8, 0]}}
  - box: {centre: [8.4, 17.45], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [5, 1], step_m: [4.8, 0]}}
  - box: {centre: [10.0, 9.0], size_m: [4.0, 1.4, 0.75], material: wood}
  - box: {centre: [18.0, 9.0], size_m: [3.0, 1.2, 0.75], material: wood}
  - box: {centre: [26.0, 9.0], size_m: [4.0, 1.4, 0.75], material: wood}
  - box: {centre: [11.0, 2.6], size_m: [1.0, 0.5, 2.0], material: metal, array: {count: [3, 1], step_m: [9.6, 0]}}
  - box: {centre: [1.2, 3.0], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [1, 6], step_m: [0, 2.4]}}
  - box: {centre: [34.8, 3.0], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [1, 6], step_m: [0, 2.4]}}
  - box: {centre: [2.6, 1.0], size_m: [0.5, 1.0, 1.4], material: metal}
  - box: {centre: [33.4, 17.0], size_m: [0.5, 1.0, 1.4], material: metal}
  - cylinder: {centre: [3.0, 9.0], radius_m: 0.3, height_m: 3.0, material: concrete}
  - cylinder: {centre: [33.0, 9.0], radius_m: 0.3, height_m: 3.0, material: concrete}

route:
  cruise_speed_m_s: 1.2
  loop_back_to_start: true
  waypoints:
    - {xy: [18, 4.5], stop_s: 2}   # start: a short stand
    - [31.5, 4.5]
    - [31.5, 13.5]
    - {xy: [18, 13.5], stop_s: 3}  # a capture mid-lap
    - [4.5, 13.5]
    - [4.5, 4.5]

people:
  - {id: walker_south, radius_m: 0.25, height_m: 1.78, speed_m_s: 1.3, path: [[7, 5.2], [29, 5.2]]}
  - {id: walker_north, radius_m: 0.22, height_m: 1.65, speed_m_s: 1.1, start_delay_s: 5, path: [[29, 12.8], [7, 12.8]]}
  - {id: walker_west, radius_m: 0.24, height_m: 1.72, speed_m_s: 0.8, start_delay_s: 10, path: [[2.5, 14], [2.5, 4]]}
