"""Stage 3: from the direction field to a quad-dominant panel mesh: cut graph, integer-grid
map (mixed-integer seamless parameterisation), quad extraction, boundary clean-up, and the
remesh driver that chains them."""
