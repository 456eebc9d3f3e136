# outdoor: a 100 x 60 m square between building facades, open to the sky.
#
# Plan (y up): facade rows on all four sides (8-20 m tall, fronts stepped back and forth, with
# pilasters, an entrance canopy and steps), streets leaving through gaps in them; 3 m raised
# sidewalks (0.15 m kerbs) along the facades with street lamps and trees; cars parked along the
# kerbs; two planted islands (x 24..46 and 54..76, y 25..35) with trees, benches and bollards.
# Ranges across the square reach 60-110 m; rays up into the sky return nothing.
#
# The route walks a figure eight on the road around both islands (lanes x = 20, 50, 80 and
# y = 20, 40): 200 m a lap, a stop every 25 m.
name: outdoor
# The interior is the square and 3 m beyond its edges (facade fronts set back behind steps, the
# landing, tree crowns over the kerbs); the ground truth (map.ply) also holds what the lidars see
# through the street gaps, the streets out to the ground slab's edge (interior_openings). With the
# square alone, 22 % of a map read "more than 0.2 m off" the truth.
interior: {min: [-3, -3, 0], max: [103, 63, 30]}
interior_openings:
  - {min: [40, -30, 0], max: [48, 0, 30]}     # south street
  - {min: [55, 60, 0], max: [62, 90, 30]}     # north street
  - {min: [-30, 25, 0], max: [0, 33, 30]}     # west street
  - {min: [100, 40, 0], max: [130, 47, 30]}   # east street
base_height_m: 1.3

materials:
  - {name: asphalt, reflectivity: 12}
  - {name: paving, reflectivity: 35}
  - {name: plaster, reflectivity: 55}
  - {name: brick, reflectivity: 30}
  - {name: glass_dark, reflectivity: 8}
  - {name: stone, reflectivity: 45}
  - {name: bark, reflectivity: 22}
  - {name: leaves, reflectivity: 38}
  - {name: metal, reflectivity: 60}
  - {name: car_paint, reflectivity: 28}
  - {name: wood, reflectivity: 35}

geometry:
  # Ground, reaching out into the streets beyond the square.
  - slab: {min: [-30, -30], max: [130, 90], z_m: [-0.3, 0.0], material: asphalt}

  # South facades (fronts at y = 0 or set back), a street gap at x 40..48.
  - box: {centre: [11, -6], size_m: [22, 12, 14], material: plaster}
  - box: {centre: [31, -6.75], size_m: [18, 10.5, 18], material: brick}
  - box: {centre: [61.5, -6], size_m: [27, 12, 10], material: plaster}
  - box: {centre: [87.5, -6.4], size_m: [25, 11.2, 16], material: stone}
  - box: {centre: [2.5, 0.2], size_m: [0.6, 0.4, 14], material: plaster, array: {count: [4, 1], step_m: [5.5, 0]}}
  - box: {centre: [77.5, -0.6], size_m: [0.6, 0.4, 16], material: stone, array: {count: [5, 1], step_m: [5, 0]}}
  - box: {centre: [61.5, 1.5], size_m: [8, 3, 0.3], base_z_m: 3.5, material: metal}   # entrance canopy
  - cylinder: {centre: [58.0, 2.7], radius_m: 0.12, height_m: 3.5, material: metal}
  - cylinder: {centre: [65.0, 2.7], radius_m: 0.12, height_m: 3.5, material: metal}
  # North facades, a street gap at x 55..62; N2's front is set back behind steps.
  - box: {centre: [15, 66], size_m: [30, 12, 12], material: brick}
  - box: {centre: [42.5, 67.5], size_m: [25, 12, 20], material: glass_dark}
  - box: {centre: [81, 66], size_m: [38, 12, 9], material: plaster}
  - box: {centre: [42.5, 60.75], size_m: [25, 1.5, 0.6], material: stone}     # landing
  - box: {centre: [42.5, 59.5], size_m: [8, 1.0, 0.45], material: stone}      # steps
  - box: {centre: [42.5, 58.5], size_m: [8, 1.0, 0.30], material: stone}
  - box: {centre: [64.5, 59.8], size_m: [0.6, 0.4, 9], material: plaster, array: {count: [7, 1], step_m: [5.5, 0]}}
  # West and east facades, street gaps at y 25..33 and 40..47.
  - box: {centre: [-6, 12.5], size_m: [12, 25, 15], material: stone}
  - box: {centre: [-6.5, 46.5], size_m: [13, 27, 11], material: plaster}
  - box: {centre: [106, 20], size_m: [12, 40, 11], material: brick}
  - box: {centre: [106.8, 53.5], size_m: [13.6, 13, 17], material: plaster}

  # Sidewalks (0.15 m kerbs) along the facades.
  - slab: {min: [0, 0], max: [40, 3], z_m: [0, 0.15], material: paving}
  - slab: {min: [48, 0], max: [100, 3], z_m: [0, 0.15], material: paving}
  - slab: {min: [0, 57], max: [55, 60], z_m: [0, 0.15], material: paving}
  - slab: {min: [62, 57], max: [100, 60], z_m: [0, 0.15], material: paving}
  - slab: {min: [0, 3], max: [3, 25], z_m: [0, 0.15], material: paving}
  - slab: {min: [0, 33], max: [3, 57], z_m: [0, 0.15], material: paving}
  - slab: {min: [97, 3], max: [100, 40], z_m: [0, 0.15], material: paving}
  - slab: {min: [97, 47], max: [100, 57], z_m: [0, 0.15], material: paving}

  # Street lamps on the sidewalks.
  - cylinder: {centre: [6, 2.4], radius_m: 0.08, height_m: 6, material: metal, array: {count: [3, 1], step_m: [12, 0]}}
  - cylinder: {centre: [54, 2.4], radius_m: 0.08, height_m: 6, material: metal, array: {count: [4, 1], step_m: [12, 0]}}
  - cylinder: {centre: [6, 57.6], radius_m: 0.08, height_m: 6, material: metal, array: {count: [4, 1], step_m: [12, 0]}}
  - cylinder: {centre: [66, 57.6], radius_m: 0.08, height_m: 6, material: metal, array: {count: [3, 1], step_m: [12, 0]}}
  - box: {centre: [6.4, 2.4], size_m: [0.8, 0.25, 0.15], base_z_m: 5.9, material: metal, array: {count: [3, 1], step_m: [12, 0]}}
  - box: {centre: [54.4, 2.4], size_m: [0.8, 0.25, 0.15], base_z_m: 5.9, material: metal, array: {count: [4, 1], step_m: [12, 0]}}

  # Street trees along the west and east sidewalks.
  - tree: {centre: [1.6, 8], trunk_radius_m: 0.15, trunk_height_m: 2.8, crown_radii_m: [2.2, 2.2, 2.0], trunk_material: bark, crown_material: leaves, array: {count: [1, 3], step_m: [0, 7]}}
  - tree: {centre: [1.6, 38], trunk_radius_m: 0.15, trunk_height_m: 2.8, crown_radii_m: [2.2, 2.2, 2.0], trunk_material: bark, crown_material: leaves, array: {count: [1, 3], step_m: [0, 7]}}
  - tree: {centre: [98.4, 9], trunk_radius_m: 0.18, trunk_height_m: 3.2, crown_radii_m: [2.5, 2.5, 2.3], trunk_material: bark, crown_material: leaves, array: {count: [1, 4], step_m: [0, 8]}}

  # Parked cars along the kerbs.
  - car: {centre: [6, 4.5], material: car_paint, array: {count: [5, 1], step_m: [6.5, 0]}}
  - car: {centre: [55, 4.5], yaw_deg: 180, material: car_paint, array: {count: [3, 1], step_m: [6.2, 0]}}
  - car: {centre: [80, 4.5], length_m: 4.8, width_m: 1.9, height_m: 1.6, material: car_paint, array: {count: [2, 1], step_m: [7, 0]}}
  - car: {centre: [8, 55.5], yaw_deg: 180, material: car_paint, array: {count: [4, 1], step_m: [6.4, 0]}}
  - car: {centre: [70, 55.5], material: car_paint, array: {count: [4, 1], step_m: [6.6, 0]}}
  - car: {centre: [4.5, 18], yaw_deg: 90, material: car_paint}
  - car: {centre: [95.5, 30], yaw_deg: -90, length_m: 5.2, width_m: 2.0, height_m: 2.1, material: car_paint}

  # Planted islands: 0.3 m planters with trees, benches and bollards at their corners.
  - slab: {min: [24, 25], max: [46, 35], z_m: [0, 0.3], material: stone}
  - slab: {min: [54, 25], max: [76, 35], z_m: [0, 0.3], material: stone}
  - tree: {centre: [28, 28], trunk_radius_m: 0.22, trunk_height_m: 3.0, crown_radii_m: [3.0, 3.0, 2.5], trunk_material: bark, crown_material: leaves, array: {count: [4, 2], step_m: [4.6, 4]}}
  - tree: {centre: [58.5, 27.5], trunk_radius_m: 0.2, trunk_height_m: 3.4, crown_radii_m: [2.6, 2.8, 2.6], trunk_material: bark, crown_material: leaves, array: {count: [3, 2], step_m: [6.5, 5]}}
  - box: {centre: [35, 30], size_m: [2.0, 0.5, 0.45], base_z_m: 0.3, material: wood}
  - box: {centre: [65, 30], size_m: [2.0, 0.5, 0.45], base_z_m: 0.3, yaw_deg: 90, material: wood}
  - cylinder: {centre: [23.5, 24.5], radius_m: 0.1, height_m: 0.9, material: metal, array: {count: [2, 2], step_m: [23, 11]}}
  - cylinder: {centre: [53.5, 24.5], radius_m: 0.1, height_m: 0.9, material: metal, array: {count: [2, 2], step_m: [23, 11]}}
  # A kiosk and an advertising column in the west lane.
  - box: {centre: [9, 30], size_m: [3.0, 2.2, 2.6], yaw_deg: 12, material: wood}
  - cylinder: {centre: [90, 44], radius_m: 0.6, height_m: 3.0, material: plaster}

route:
  cruise_speed_m_s: 1.2
  loop_back_to_start: true
  waypoints:
    - {xy: [35, 20], stop_s: 4}
    - [20, 20]
    - {xy: [20, 30], stop_s: 4}
    - [20, 40]
    - {xy: [35, 40], stop_s: 4}
    - [50, 40]
    - {xy: [50, 30], stop_s: 4}
    - [50, 20]             # west loop done: 15 m from the start
    - {xy: [65, 20], stop_s: 3}
    - [80, 20]
    - {xy: [80, 30], stop_s: 4}
    - [80, 40]
    - {xy: [65, 40], stop_s: 4}
    - [50, 40]
    - {xy: [50, 30], stop_s: 5}
    - [50, 20]

people:
  - {id: kerb_south, radius_m: 0.25, height_m: 1.78, speed_m_s: 1.3, path: [[5, 7.2], [95, 7.2]]}
  - {id: kerb_north, radius_m: 0.23, height_m: 1.66, speed_m_s: 1.1, start_delay_s: 4, path: [[95, 52.8], [5, 52.8]]}
  - {id: crossing, radius_m: 0.24, height_m: 1.74, speed_m_s: 1.2, path: [[51.5, 8], [51.5, 52]]}
  - {id: diagonal, radius_m: 0.22, height_m: 1.60, speed_m_s: 1.0, start_delay_s: 2, path: [[13, 46], [16, 14]]}
  - {id: island_b, radius_m: 0.24, height_m: 1.82, speed_m_s: 0.9, path: [[56, 22.5], [78, 22.5], [78, 37.5], [56, 37.5]]}
  - {id: jogger, radius_m: 0.22, height_m: 1.75, speed_m_s: 2.6, path: [[87, 8], [87, 50]]}
  - {id: stroller, radius_m: 0.3, height_m: 1.70, speed_m_s: 0.5, start_delay_s: 15, path: [[30, 22.5], [42, 22.5]]}
