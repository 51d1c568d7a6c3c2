# Buckley-Leverett case of the paper (section 5.2, figure 13), edge length about 0.5 m: a
# 100 m x 10 m x 1 m box, one region, porosity 0.2, fully saturated with oil; water is injected
# through the face x = 0 at 9.87e-6 m/s and the pressure is fixed on the face x = 100 m (the
# solver issue adds those boundary conditions); both viscosities 1 cP, S_iw = 0, compared with
# the analytical solution at t = 5e5 s. Schema: data/README.md.
name: buckley_leverett_fine
box: {x: [0, 100], y: [0, 10], z: [0, 1]}
mesh:
  target_edge_length: 0.5   # m
  tetgen: {max_volume: 0.015}   # m^3, about a regular tet of edge 0.5 m
curves:
  - {name: bottom_south, degree: 1, control_points: [[0, 0, 0], [100, 0, 0]]}
  - {name: bottom_north, degree: 1, control_points: [[0, 10, 0], [100, 10, 0]]}
  - {name: bottom_west, degree: 1, control_points: [[0, 0, 0], [0, 10, 0]]}
  - {name: bottom_east, degree: 1, control_points: [[100, 0, 0], [100, 10, 0]]}
  - {name: top_south, degree: 1, control_points: [[0, 0, 1], [100, 0, 1]]}
  - {name: top_north, degree: 1, control_points: [[0, 10, 1], [100, 10, 1]]}
  - {name: top_west, degree: 1, control_points: [[0, 0, 1], [0, 10, 1]]}
  - {name: top_east, degree: 1, control_points: [[100, 0, 1], [100, 10, 1]]}
patches:
  - {name: bottom, role: bottom, curves: [bottom_south, bottom_north, bottom_west, bottom_east]}
  - {name: top, role: top, curves: [top_south, top_north, top_west, top_east]}
regions:
  - {name: sand, seed: [50, 5, 0.5], porosity: 0.2, kh: 1000, kv_kh: 1.0}
simulation:
  end_time: 5.0e5         # s
  viscosity_water: 1.0    # cP
  viscosity_oil: 1.0      # cP
  swi: 0.0
  initial_sw: 0.0
  brooks_corey_lambda: 2.0
  pressure: fixed         # 1D displacement: the total velocity is uniform and does not depend on the
                          # saturation, so the total flux of the first solve is exact (see data/README.md)
  inflow: {surface: side_xmin, velocity: 9.87e-6}   # m/s of water through the face x = 0
  outlet: {surface: side_xmax, pressure: 0}         # bar on the face x = 100 m
  outputs: 5
