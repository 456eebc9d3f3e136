# repeating_bays: one floor of a car park, 60 x 20 m under a 2.8 m slab, whose structure repeats every
# 7.5 m: column rows, ceiling beams and the same parked cars in every bay. Two submaps one bay apart
# look alike, so a place-recognition front end proposes the wrong bay and GICP fits it; along the
# aisle the only non-repeating things are the end walls and one ramp-house (core/loop/README.md).
#
# Plan (y up): columns 0.5 x 0.5 m at x = 7.5 k (k = 1..7) in two rows, y 6.5 and 13.5; a beam under
# the slab over each column line; two cars per bay along each long wall (noses to the wall), every
# bay alike; the aisle between the column rows. The route is one loop of the aisle, east along
# y 8.5 and back west along y 11.5 (~117 m a lap, ~100 s), so a 200 s walk passes every bay four times.
name: repeating_bays
interior: {min: [0, 0, 0], max: [60, 20, 2.8]}
base_height_m: 1.3

materials:
  - {name: asphalt, reflectivity: 10}
  - {name: concrete, reflectivity: 45}
  - {name: car_paint, reflectivity: 55}
  - {name: metal, reflectivity: 60}

geometry:
  - slab: {min: [-0.5, -0.5], max: [60.5, 20.5], z_m: [-0.2, 0.0], material: asphalt}
  - slab: {min: [-0.5, -0.5], max: [60.5, 20.5], z_m: [2.8, 3.0], material: concrete}

  - wall:
      points: [[0, 0], [60, 0], [60, 20], [0, 20]]
      closed: true
      thickness_m: 0.3
      height_m: 2.8
      material: concrete
      openings:
        - {segment: 1, at_m: 10.0, width_m: 6.0, top_m: 2.4}   # the east entry, onto nothing
  # Columns and the beams over their lines.
  - box: {centre: [7.5, 6.5], size_m: [0.5, 0.5, 2.8], material: concrete, array: {count: [7, 2], step_m: [7.5, 7.0]}}
  - box: {centre: [7.5, 10.0], size_m: [0.4, 20.0, 0.45], base_z_m: 2.35, material: concrete, array: {count: [7, 1], step_m: [7.5, 0]}}
  # Two cars per 7.5 m bay along each long wall, the same two in every bay.
  - car: {centre: [2.4, 2.6], yaw_deg: 90, material: car_paint, array: {count: [8, 1], step_m: [7.5, 0]}}
  - car: {centre: [5.1, 2.6], yaw_deg: 90, length_m: 4.7, width_m: 1.85, height_m: 1.6, material: car_paint, array: {count: [8, 1], step_m: [7.5, 0]}}
  - car: {centre: [2.4, 17.4], yaw_deg: 270, length_m: 4.7, width_m: 1.85, height_m: 1.6, material: car_paint, array: {count: [8, 1], step_m: [7.5, 0]}}
  - car: {centre: [5.1, 17.4], yaw_deg: 270, material: car_paint, array: {count: [8, 1], step_m: [7.5, 0]}}
  # The one thing that does not repeat: a stair and lift house in the north-west corner.
  - box: {centre: [2.0, 10.0], size_m: [3.0, 4.0, 2.8], material: concrete}
  - box: {centre: [3.7, 10.0], size_m: [0.3, 1.2, 2.1], material: metal}

route:
  cruise_speed_m_s: 1.2
  loop_back_to_start: true
  waypoints:
    - {xy: [6.5, 8.5], stop_s: 2}   # start: a short stand in the aisle
    - [30.0, 8.5]
    - [55.0, 8.5]
    - [57.0, 10.0]
    - [55.0, 11.5]
    - {xy: [30.0, 11.5], stop_s: 2}  # a capture mid-lap
    - [7.0, 11.5]
    - [5.3, 10.0]

people:
  - {id: walker_aisle, radius_m: 0.25, height_m: 1.8, speed_m_s: 1.2, start_delay_s: 15, path: [[10, 10.0], [50, 10.0]]}
