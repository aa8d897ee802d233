"""Stage 2: the smoothed conjugate direction field (free/fixed faces, stretch matrix)."""
