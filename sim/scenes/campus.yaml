# campus: one 100 x 50 m floor of a university building, 3.2 m ceiling.
#
# Plan (y up): a ring of 3 m corridors (centre lines y = 15.5 and 34.5, x = 22 and 78) split by
# a cross corridor at x = 50, so the corridors form two loops around two blocks of seminar
# rooms. Lecture halls line the south wall, labs the north wall, offices the west and east
# ends; many doors stand open. Pillars stand along the long corridors, 0.1 m off the walls.
#
# The route walks a figure eight: the west loop, then the east loop with a detour through
# lecture hall S4 (in by one door, out by the other), back down the cross corridor to the start
# (199 m a lap, ~220 s with the stops).
name: campus
interior: {min: [0, 0, 0], max: [100, 50, 3.2]}
base_height_m: 1.3

materials:
  - {name: terrazzo, reflectivity: 25}
  - {name: ceiling_tile, reflectivity: 70}
  - {name: paint, reflectivity: 75}
  - {name: concrete, reflectivity: 45}
  - {name: wood, reflectivity: 35}
  - {name: metal, reflectivity: 60}
  - {name: linoleum, reflectivity: 15}

geometry:
  - slab: {min: [-0.5, -0.5], max: [100.5, 50.5], z_m: [-0.2, 0.0], material: terrazzo}
  - slab: {min: [-0.5, -0.5], max: [100.5, 50.5], z_m: [3.2, 3.4], material: ceiling_tile}

  - wall:
      points: [[0, 0], [100, 0], [100, 50], [0, 50]]
      closed: true
      thickness_m: 0.3
      height_m: 3.2
      material: concrete
      openings:
        - {segment: 0, at_m: 27.5, width_m: 3.0, bottom_m: 1.0, top_m: 2.6}
        - {segment: 0, at_m: 42.5, width_m: 3.0, bottom_m: 1.0, top_m: 2.6}
        - {segment: 0, at_m: 57.5, width_m: 3.0, bottom_m: 1.0, top_m: 2.6}
        - {segment: 0, at_m: 72.5, width_m: 3.0, bottom_m: 1.0, top_m: 2.6}
        - {segment: 2, at_m: 30, width_m: 3.0, bottom_m: 1.0, top_m: 2.6}
        - {segment: 2, at_m: 56.5, width_m: 3.0, bottom_m: 1.0, top_m: 2.6}

  # The ring's outer walls: south (lecture halls behind, doors at x = at_m) and north (labs).
  - wall:
      points: [[0, 14], [100, 14]]
      thickness_m: 0.2
      height_m: 3.2
      material: paint
      openings:
        - {segment: 0, at_m: 10, width_m: 1.0}
        - {segment: 0, at_m: 27, width_m: 1.2}
        - {segment: 0, at_m: 32, width_m: 1.2}
        - {segment: 0, at_m: 42.5, width_m: 1.6}
        - {segment: 0, at_m: 53, width_m: 1.6}
        - {segment: 0, at_m: 62, width_m: 1.6}
        - {segment: 0, at_m: 72, width_m: 1.2}
        - {segment: 0, at_m: 90, width_m: 1.0}
  - wall:
      points: [[0, 36], [100, 36]]
      thickness_m: 0.2
      height_m: 3.2
      material: paint
      openings:
        - {segment: 0, at_m: 10, width_m: 1.0}
        - {segment: 0, at_m: 29, width_m: 1.2}
        - {segment: 0, at_m: 44, width_m: 1.2}
        - {segment: 0, at_m: 56, width_m: 1.2}
        - {segment: 0, at_m: 71, width_m: 1.2}
        - {segment: 0, at_m: 90, width_m: 1.0}
  # West and east ends of the ring (offices behind), doors at y = 14 + at_m.
  - wall:
      points: [[20.5, 14], [20.5, 36]]
      thickness_m: 0.2
      height_m: 3.2
      material: paint
      openings: [{segment: 0, at_m: 5, width_m: 1.0}, {segment: 0, at_m: 17, width_m: 1.0}]
  - wall:
      points: [[79.5, 14], [79.5, 36]]
      thickness_m: 0.2
      height_m: 3.2
      material: paint
      openings: [{segment: 0, at_m: 5, width_m: 1.0}, {segment: 0, at_m: 17, width_m: 1.0}]

  # Room partitions: lecture halls, labs, end offices.
  - wall: {points: [[20.5, 0], [20.5, 14]], thickness_m: 0.15, height_m: 3.2, material: paint}
  - wall: {points: [[35, 0], [35, 14]], thickness_m: 0.15, height_m: 3.2, material: paint}
  - wall: {points: [[50, 0], [50, 14]], thickness_m: 0.15, height_m: 3.2, material: paint}
  - wall: {points: [[65, 0], [65, 14]], thickness_m: 0.15, height_m: 3.2, material: paint}
  - wall: {points: [[79.5, 0], [79.5, 14]], thickness_m: 0.15, height_m: 3.2, material: paint}
  - wall: {points: [[20.5, 36], [20.5, 50]], thickness_m: 0.15, height_m: 3.2, material: paint}
  - wall: {points: [[37, 36], [37, 50]], thickness_m: 0.15, height_m: 3.2, material: paint}
  - wall: {points: [[50, 36], [50, 50]], thickness_m: 0.15, height_m: 3.2, material: paint}
  - wall: {points: [[63, 36], [63, 50]], thickness_m: 0.15, height_m: 3.2, material: paint}
  - wall: {points: [[79.5, 36], [79.5, 50]], thickness_m: 0.15, height_m: 3.2, material: paint}
  - wall: {points: [[0, 25], [20.5, 25]], thickness_m: 0.15, height_m: 3.2, material: paint}
  - wall: {points: [[79.5, 25], [100, 25]], thickness_m: 0.15, height_m: 3.2, material: paint}

  # Seminar blocks inside the loops; segments 0 south (x up), 1 east, 2 north (x down), 3 west.
  - wall:
      points: [[23.5, 17], [48.5, 17], [48.5, 33], [23.5, 33]]
      closed: true
      thickness_m: 0.2
      height_m: 3.2
      material: paint
      openings:
        - {segment: 0, at_m: 6.5, width_m: 1.2}
        - {segment: 0, at_m: 18.5, width_m: 1.2}
        - {segment: 1, at_m: 8, width_m: 1.2}
        - {segment: 2, at_m: 6.5, width_m: 1.2}
        - {segment: 2, at_m: 18.5, width_m: 1.2}
        - {segment: 3, at_m: 8, width_m: 1.2}
  - wall:
      points: [[51.5, 17], [76.5, 17], [76.5, 33], [51.5, 33]]
      closed: true
      thickness_m: 0.2
      height_m: 3.2
      material: paint
      openings:
        - {segment: 0, at_m: 6.5, width_m: 1.2}
        - {segment: 0, at_m: 18.5, width_m: 1.2}
        - {segment: 1, at_m: 8, width_m: 1.2}
        - {segment: 2, at_m: 6.5, width_m: 1.2}
        - {segment: 2, at_m: 18.5, width_m: 1.2}
        - {segment: 3, at_m: 8, width_m: 1.2}
  - wall: {points: [[36, 17], [36, 33]], thickness_m: 0.15, height_m: 3.2, material: paint}
  - wall: {points: [[64, 17], [64, 33]], thickness_m: 0.15, height_m: 3.2, material: paint}

  # Pillars along the long corridors (0.1 m off the wall faces) and in the halls.
  - cylinder: {centre: [27.5, 14.45], radius_m: 0.25, height_m: 3.2, material: concrete, array: {count: [2, 1], step_m: [10, 0]}}
  - cylinder: {centre: [45.0, 14.45], radius_m: 0.25, height_m: 3.2, material: concrete}
  - cylinder: {centre: [57.5, 14.45], radius_m: 0.25, height_m: 3.2, material: concrete}
  - cylinder: {centre: [70.0, 14.45], radius_m: 0.25, height_m: 3.2, material: concrete}
  - cylinder: {centre: [32.5, 35.55], radius_m: 0.25, height_m: 3.2, material: concrete}
  - cylinder: {centre: [40.0, 35.55], radius_m: 0.25, height_m: 3.2, material: concrete}
  - cylinder: {centre: [60.0, 35.55], radius_m: 0.25, height_m: 3.2, material: concrete, array: {count: [2, 1], step_m: [7.5, 0]}}
  - cylinder: {centre: [27.75, 11.5], radius_m: 0.3, height_m: 3.2, material: concrete, array: {count: [4, 1], step_m: [15, 0]}}
  - cylinder: {centre: [28.75, 45], radius_m: 0.3, height_m: 3.2, material: concrete}
  - cylinder: {centre: [71.25, 45], radius_m: 0.3, height_m: 3.2, material: concrete}

  # Lecture halls: rows of benches.
  - box: {centre: [27.75, 3.0], size_m: [10, 0.5, 0.75], material: wood, array: {count: [4, 2], step_m: [15, 2.5]}}
  - box: {centre: [27.75, 8.0], size_m: [10, 0.5, 0.75], material: wood, array: {count: [2, 1], step_m: [15, 0]}}
  - box: {centre: [72.25, 8.0], size_m: [10, 0.5, 0.75], material: wood}
  - box: {centre: [57.5, 6.5], size_m: [10, 0.5, 0.75], material: wood}
  - box: {centre: [6, 4], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [3, 2], step_m: [4, 4]}}
  - box: {centre: [94, 4], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [3, 2], step_m: [-4, 4]}}
  # Labs: benches and tall cupboards.
  - box: {centre: [28.75, 41], size_m: [9, 1.2, 0.9], material: metal}
  - box: {centre: [43.5, 42], size_m: [8, 1.2, 0.9], material: metal}
  - box: {centre: [56.5, 42], size_m: [8, 1.2, 0.9], material: metal}
  - box: {centre: [71.25, 41], size_m: [9, 1.2, 0.9], material: metal}
  - box: {centre: [38, 49.4], size_m: [11, 0.6, 2.2], material: metal}
  - box: {centre: [62, 49.4], size_m: [11, 0.6, 2.2], material: metal}
  - box: {centre: [10, 45], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [3, 1], step_m: [4, 0]}}
  - box: {centre: [90, 45], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [3, 1], step_m: [-4, 0]}}
  # End offices.
  - box: {centre: [4, 19], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [3, 2], step_m: [5, 3]}}
  - box: {centre: [4, 30], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [3, 2], step_m: [5, 3]}}
  - box: {centre: [96, 19], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [3, 2], step_m: [-5, 3]}}
  - box: {centre: [96, 30], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [3, 2], step_m: [-5, 3]}}
  # Seminar rooms: tables and a cupboard each.
  - box: {centre: [30, 25], size_m: [5, 2, 0.75], material: wood}
  - box: {centre: [42, 25], size_m: [5, 2, 0.75], material: wood}
  - box: {centre: [58, 25], size_m: [5, 2, 0.75], material: wood}
  - box: {centre: [70, 25], size_m: [5, 2, 0.75], material: wood}
  - box: {centre: [24.2, 30], size_m: [0.6, 1.2, 1.9], material: metal}
  - box: {centre: [75.8, 20], size_m: [0.6, 1.2, 1.9], material: metal}
  # In the corridors: benches in wall niches' place, a vending machine, a notice board.
  - box: {centre: [49.0, 21.0], size_m: [0.6, 1.6, 0.45], material: wood}
  - box: {centre: [81.0, 28.0], size_m: [0.8, 0.9, 1.8], yaw_deg: 0, material: metal}
  - box: {centre: [33.0, 14.25], size_m: [1.2, 0.3, 0.9], material: wood}

route:
  cruise_speed_m_s: 1.2
  loop_back_to_start: true
  waypoints:
    - {xy: [40, 15.5], stop_s: 4}
    - {xy: [25, 15.5], stop_s: 4}
    - [22, 15.5]
    - {xy: [22, 28], stop_s: 4}
    - [22, 34.5]
    - {xy: [36, 34.5], stop_s: 4}
    - [50, 34.5]
    - {xy: [50, 25], stop_s: 4}
    - [50, 15.5]           # west loop done: 10 m from the start
    - [53, 15.5]
    - [53, 10]             # through lecture hall S4
    - {xy: [57.5, 10], stop_s: 5}
    - [62, 10]
    - [62, 15.5]
    - {xy: [70, 15.5], stop_s: 3}
    - [78, 15.5]
    - {xy: [78, 25], stop_s: 4}
    - [78, 34.5]
    - {xy: [64, 34.5], stop_s: 4}
    - [50, 34.5]
    - {xy: [50, 25], stop_s: 3}
    - [50, 15.5]

people:
  - {id: corridor_south, radius_m: 0.25, height_m: 1.80, speed_m_s: 1.3, path: [[22.5, 16.3], [78, 16.3]]}
  - {id: corridor_north, radius_m: 0.23, height_m: 1.68, speed_m_s: 1.1, start_delay_s: 2, path: [[78, 33.8], [22.5, 33.8]]}
  - {id: cross, radius_m: 0.24, height_m: 1.75, speed_m_s: 1.0, path: [[50.8, 16.5], [50.8, 33.5]]}
  - {id: corridor_west, radius_m: 0.22, height_m: 1.62, speed_m_s: 0.9, start_delay_s: 5, path: [[22.9, 33.5], [22.9, 16.5]]}
  - {id: lecture_s2, radius_m: 0.24, height_m: 1.85, speed_m_s: 0.7, path: [[23.5, 12.6], [33.5, 12.6]]}
  - {id: lab_n3, radius_m: 0.23, height_m: 1.72, speed_m_s: 0.8, start_delay_s: 10, path: [[39, 39], [48, 39], [48, 46]]}
