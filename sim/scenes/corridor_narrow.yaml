# corridor_narrow: a long, bare 2.2 m corridor ring (centre line 44 x 6 m, 100 m a lap) under a
# 2.7 m ceiling, closed at both ends: the hardest case for the long axis.
#
# Plan (y up): offices along the south (y 0..3.9) and north (y 12.1..16) outer walls, a service core
# of storage rooms inside the ring. Doors are 0.9 m and 8-13 m apart, half of them closed (a leaf
# 2 cm proud of the wall); nothing else breaks the walls, floor or ceiling of the 44 m straights.
# The route starts with a 2 s stand and stops once, mid-lap.
name: corridor_narrow
interior: {min: [0, 0, 0], max: [50, 16, 2.7]}
base_height_m: 1.3

materials:
  - {name: vinyl, reflectivity: 20}
  - {name: ceiling_tile, reflectivity: 70}
  - {name: paint, reflectivity: 80}
  - {name: concrete, reflectivity: 45}
  - {name: wood, reflectivity: 35}
  - {name: metal, reflectivity: 60}
  - {name: door, reflectivity: 30}

geometry:
  - slab: {min: [-0.5, -0.5], max: [50.5, 16.5], z_m: [-0.2, 0.0], material: vinyl}
  - slab: {min: [-0.5, -0.5], max: [50.5, 16.5], z_m: [2.7, 2.9], material: ceiling_tile}

  - wall:
      points: [[0, 0], [50, 0], [50, 16], [0, 16]]
      closed: true
      thickness_m: 0.3
      height_m: 2.7
      material: concrete
      openings:
        - {segment: 0, at_m: 10.0, width_m: 2.0, bottom_m: 0.9, top_m: 2.1}
        - {segment: 0, at_m: 30.0, width_m: 2.0, bottom_m: 0.9, top_m: 2.1}
        - {segment: 2, at_m: 18.0, width_m: 2.0, bottom_m: 0.9, top_m: 2.1}

  # The corridor's outer wall: segment 0 the south side (x growing from 1.9), segment 2 the north
  # side (x falling from 48.1). The short sides have no doors.
  - wall:
      points: [[1.9, 3.9], [48.1, 3.9], [48.1, 12.1], [1.9, 12.1]]
      closed: true
      thickness_m: 0.15
      height_m: 2.7
      material: paint
      openings:
        - {segment: 0, at_m: 8.0, width_m: 0.9}
        - {segment: 0, at_m: 33.0, width_m: 0.9}
        - {segment: 2, at_m: 6.0, width_m: 0.9}
        - {segment: 2, at_m: 31.0, width_m: 0.9}
  - box: {centre: [21.9, 3.985], size_m: [0.85, 0.02, 2.05], material: door}
  - box: {centre: [43.9, 3.985], size_m: [0.85, 0.02, 2.05], material: door}
  - box: {centre: [30.1, 12.015], size_m: [0.85, 0.02, 2.05], material: door}
  - box: {centre: [7.1, 12.015], size_m: [0.85, 0.02, 2.05], material: door}
  # The inner core: storage rooms, one door on each long side.
  - wall:
      points: [[4.1, 6.1], [45.9, 6.1], [45.9, 9.9], [4.1, 9.9]]
      closed: true
      thickness_m: 0.15
      height_m: 2.7
      material: paint
      openings:
        - {segment: 0, at_m: 20.0, width_m: 1.0}
        - {segment: 2, at_m: 25.0, width_m: 1.0}
  - wall: {points: [[15, 6.1], [15, 9.9]], thickness_m: 0.15, height_m: 2.7, material: paint}
  - wall: {points: [[35, 6.1], [35, 9.9]], thickness_m: 0.15, height_m: 2.7, material: paint}
  # Office partitions.
  - wall: {points: [[1.9, 0], [1.9, 3.9]], thickness_m: 0.15, height_m: 2.7, material: paint}
  - wall: {points: [[48.1, 0], [48.1, 3.9]], thickness_m: 0.15, height_m: 2.7, material: paint}
  - wall: {points: [[1.9, 12.1], [1.9, 16]], thickness_m: 0.15, height_m: 2.7, material: paint}
  - wall: {points: [[48.1, 12.1], [48.1, 16]], thickness_m: 0.15, height_m: 2.7, material: paint}
  - wall: {points: [[14, 0], [14, 3.9]], thickness_m: 0.15, height_m: 2.7, material: paint}
  - wall: {points: [[26, 0], [26, 3.9]], thickness_m: 0.15, height_m: 2.7, material: paint}
  - wall: {points: [[38, 0], [38, 3.9]], thickness_m: 0.15, height_m: 2.7, material: paint}
  - wall: {points: [[12, 12.1], [12, 16]], thickness_m: 0.15, height_m: 2.7, material: paint}
  - wall: {points: [[25, 12.1], [25, 16]], thickness_m: 0.15, height_m: 2.7, material: paint}
  - wall: {points: [[37, 12.1], [37, 16]], thickness_m: 0.15, height_m: 2.7, material: paint}
  # Furniture in the open offices and the storage rooms.
  - box: {centre: [6.0, 0.6], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [4, 1], step_m: [12, 0]}}
  - box: {centre: [8.0, 15.4], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [4, 1], step_m: [12, 0]}}
  - box: {centre: [10.0, 8.0], size_m: [0.6, 3.0, 2.0], material: metal, array: {count: [3, 1], step_m: [13, 0]}}

route:
  cruise_speed_m_s: 1.2
  loop_back_to_start: true
  waypoints:
    - {xy: [25, 5], stop_s: 2}
    - [47, 5]
    - [47, 11]
    - {xy: [25, 11], stop_s: 3}
    - [3, 11]
    - [3, 5]

people:
  - {id: walker_south, radius_m: 0.23, height_m: 1.75, speed_m_s: 1.2, start_delay_s: 4, path: [[45, 5.6], [5, 5.6]]}
  - {id: walker_north, radius_m: 0.24, height_m: 1.80, speed_m_s: 1.0, start_delay_s: 20, path: [[5, 10.4], [45, 10.4]]}
