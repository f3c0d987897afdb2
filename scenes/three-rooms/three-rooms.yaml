# A 15 m × 10 m plan (conav/examples/make_office_map.rs): a corridor with three
# rooms above it behind 0.9 m doors, a table, a shelf and a pillar.
image: three-rooms.pgm
resolution: 0.05
origin: [-0.5, -0.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
