€plan: door-left
product: front door, left
features:
  - {name: fender-top, module: door, gap_mm: {nominal: 4.0, tolerance: 0.3}, flush_mm: {nominal: 0, tolerance: 0.5}, marker: [0.1, 0.2]}
  - {name: sill, module: door, gap_mm: {nominal: 5.0, tolerance: 0.3}, edge: rounded, edge_radius_mm: 1.5, frames: 3, reference: right}
