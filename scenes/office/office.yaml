# The conav office floor plan (conav/examples/make_office_map.rs): a 10 m × 7 m
# building with a meeting room, a C-shaped reception counter and furniture.
image: office.pgm
resolution: 0.05
origin: [-0.5, -0.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
