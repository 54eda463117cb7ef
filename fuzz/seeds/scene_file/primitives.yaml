frame: laser
primitives:
  - {type: rectangle, size: [300, 300], pose: {translation: [0, 0, 240]}}
  - {type: box, size: [10, 10, 5], pose: {translation: [0, 0, 215]}}
  - {type: cylinder, radius: 8, length: 60, angles_deg: [-180, 180], pose: {translation: [10, 5, 225]}}
  - {type: sphere, centre: [-15, 5, 220], radius: 6}
  - {type: heightfield, cell: 2, heights: [[0, 1, 0, 2], [1, 2, 1, 0], [0, 3, 1, 1]], pose: {translation: [-5, -20, 230]}}
