# corridor_l: a 4 m wide corridor ring round an L-shaped block (84 m a lap) under a 3.5 m ceiling,
# with pillars along the outer wall, ceiling lights, doors on both sides and one side opening
# into an open-plan area: a wide, cluttered ring with six turns, two of them concave.
#
# Centre line (y up): (4,4) -> (30,4) -> (30,20) -> (18,20) -> (18,12) -> (4,12) -> (4,4); the
# corridor's walls are the centre line offset by 2 m each way. The route starts with a 2 s stand
# and stops once, mid-lap.
name: corridor_l
interior: {min: [0, 0, 0], max: [34, 24, 3.5]}
base_height_m: 1.3

materials:
  - {name: carpet, reflectivity: 12}
  - {name: ceiling_tile, reflectivity: 70}
  - {name: paint, reflectivity: 80}
  - {name: concrete, reflectivity: 45}
  - {name: wood, reflectivity: 35}
  - {name: metal, reflectivity: 60}
  - {name: light, reflectivity: 90}

geometry:
  - slab: {min: [-0.5, -0.5], max: [34.5, 24.5], z_m: [-0.2, 0.0], material: carpet}
  - slab: {min: [-0.5, -0.5], max: [34.5, 24.5], z_m: [3.5, 3.7], material: ceiling_tile}

  # Building shell: the corridor's outer wall is the building's, with windows.
  - wall:
      points: [[2, 2], [32, 2], [32, 22], [16, 22], [16, 14], [2, 14]]
      closed: true
      thickness_m: 0.3
      height_m: 3.5
      material: concrete
      openings:
        - {segment: 0, at_m: 6.0, width_m: 2.5, bottom_m: 0.9, top_m: 2.4}
        - {segment: 0, at_m: 20.0, width_m: 2.5, bottom_m: 0.9, top_m: 2.4}
        - {segment: 1, at_m: 10.0, width_m: 2.5, bottom_m: 0.9, top_m: 2.4}
        - {segment: 3, at_m: 4.0, width_m: 1.2}
        - {segment: 4, at_m: 7.0, width_m: 2.5, bottom_m: 0.9, top_m: 2.4}
  # The inner block: segment 0 south side (x 6..28), 1 east (y 6..18), 2 north of the east bar
  # (x 28..20), 3 west of the east bar (y 18..10), 4 north of the west bar (x 20..6), 5 west.
  # Segment 4 opens for 6 m into an open-plan area; the others have doors.
  - wall:
      points: [[6, 6], [28, 6], [28, 18], [20, 18], [20, 10], [6, 10]]
      closed: true
      thickness_m: 0.15
      height_m: 3.5
      material: paint
      openings:
        - {segment: 0, at_m: 5.0, width_m: 1.2}
        - {segment: 0, at_m: 15.0, width_m: 1.2}
        - {segment: 1, at_m: 8.0, width_m: 1.2}
        - {segment: 3, at_m: 4.0, width_m: 1.2}
        - {segment: 4, at_m: 8.0, width_m: 6.0, top_m: 3.5}
  - wall: {points: [[12, 6], [12, 10]], thickness_m: 0.15, height_m: 3.5, material: paint}
  - wall: {points: [[20, 6], [20, 10]], thickness_m: 0.15, height_m: 3.5, material: paint}
  - wall: {points: [[20, 13], [28, 13]], thickness_m: 0.15, height_m: 3.5, material: paint}
  # Open-plan desks behind the opening, furniture in the rooms.
  - box: {centre: [14.0, 8.0], size_m: [1.6, 0.8, 0.75], material: wood, array: {count: [3, 2], step_m: [2.0, 1.2]}}
  - box: {centre: [8.0, 8.0], size_m: [3.0, 1.2, 0.75], material: wood}
  - box: {centre: [24.0, 9.5], size_m: [3.0, 1.2, 0.75], material: wood}
  - box: {centre: [24.0, 16.0], size_m: [0.6, 2.0, 2.0], material: metal}
  # Pillars 0.6 m off the outer wall, every 6 m along the long sides.
  - cylinder: {centre: [7.0, 2.6], radius_m: 0.25, height_m: 3.5, material: concrete, array: {count: [4, 1], step_m: [6, 0]}}
  - cylinder: {centre: [31.4, 8.0], radius_m: 0.25, height_m: 3.5, material: concrete, array: {count: [1, 2], step_m: [0, 6]}}
  - cylinder: {centre: [22.0, 21.4], radius_m: 0.25, height_m: 3.5, material: concrete, array: {count: [2, 1], step_m: [6, 0]}}
  # Ceiling lights (0.6 x 1.2 m, 5 cm deep) every 4 m along the corridor's centre line.
  - box: {centre: [6.0, 4.0], size_m: [1.2, 0.6, 0.05], base_z_m: 3.45, material: light, array: {count: [6, 1], step_m: [4, 0]}}
  - box: {centre: [30.0, 8.0], size_m: [0.6, 1.2, 0.05], base_z_m: 3.45, material: light, array: {count: [1, 3], step_m: [0, 4]}}
  - box: {centre: [22.0, 20.0], size_m: [1.2, 0.6, 0.05], base_z_m: 3.45, material: light, array: {count: [2, 1], step_m: [4, 0]}}
  - box: {centre: [18.0, 16.0], size_m: [0.6, 1.2, 0.05], base_z_m: 3.45, material: light}
  - box: {centre: [8.0, 12.0], size_m: [1.2, 0.6, 0.05], base_z_m: 3.45, material: light, array: {count: [2, 1], step_m: [6, 0]}}
  # A bench and a bin on the corridor's edges.
  - box: {centre: [26.0, 2.45], size_m: [1.5, 0.4, 0.45], material: wood}
  - cylinder: {centre: [2.5, 8.0], radius_m: 0.2, height_m: 0.7, material: metal}

route:
  cruise_speed_m_s: 1.2
  loop_back_to_start: true
  waypoints:
    - {xy: [17, 4], stop_s: 2}
    - [30, 4]
    - [30, 20]
    - {xy: [18, 20], stop_s: 3}
    - [18, 12]
    - [4, 12]
    - [4, 4]

people:
  - {id: walker_east, radius_m: 0.25, height_m: 1.78, speed_m_s: 1.2, start_delay_s: 8, path: [[29, 18], [29, 6]]}
  - {id: walker_south, radius_m: 0.23, height_m: 1.70, speed_m_s: 1.0, path: [[6, 4.8], [28, 4.8]]}
